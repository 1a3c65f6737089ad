// Parameter table: stable IDs, ranges, typed errors naming the field, and the shipped config file.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "adcs/flight/flight_core.hpp"
#include "adcs/flight/parameter_table.hpp"

using namespace adcs::flight;

TEST(FlightParameters, TableIsSortedUniqueAndDefaultsValidate) {
  const auto table = parameterTable();
  ASSERT_GT(table.size(), 80u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(table[i - 1].id, table[i].id) << table[i].name;
    }
    EXPECT_TRUE(names.insert(std::string(table[i].name)).second) << table[i].name;
    EXPECT_EQ(findParameter(table[i].id), &table[i]);
    EXPECT_EQ(findParameter(table[i].name), &table[i]);
  }
  const FlightParameters defaults;
  EXPECT_TRUE(validate(defaults).has_value());
}

TEST(FlightParameters, SeedDefaults) {
  const FlightParameters p;
  // JNANAM "Triggers" and "Analyses".
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0103), 2.72);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0104), 0.035);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0105), 0.087);
  // PD gains: the seed's axis ratios 17:161:139 and 152:117:142, scaled (docs/flight.md "PD gains").
  EXPECT_NEAR(*getParameter(p, 0x0603) / *getParameter(p, 0x0602), 161.0 / 17.0, 1e-12);
  EXPECT_NEAR(*getParameter(p, 0x0604) / *getParameter(p, 0x0602), 139.0 / 17.0, 1e-12);
  EXPECT_NEAR(*getParameter(p, 0x0606) / *getParameter(p, 0x0605), 117.0 / 152.0, 1e-12);
  EXPECT_NEAR(*getParameter(p, 0x0607) / *getParameter(p, 0x0605), 142.0 / 152.0, 1e-12);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0608), 1.2);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0609), 2.0);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0705), 0.048);  // eq. 86
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0706), 0.051);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0707), 0.047);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0703), 0.33);
  // Pegasus tables 4.7 / 4.8.
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0511), 5e3);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x0512), 10.0);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x060A), 1e-5);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x060B), 100.0);
  EXPECT_DOUBLE_EQ(*getParameter(p, 0x060C), 250.0);
}

TEST(FlightParameters, EveryEntryRoundTripsAndRejectsOutOfRange) {
  for (const auto& e : parameterTable()) {
    FlightParameters p;
    const double mid = e.kind == ParamKind::Real ? 0.5 * (e.min + e.max) : std::floor(0.5 * (e.min + e.max));
    ASSERT_TRUE(setParameter(p, e.id, mid).has_value()) << e.name;
    EXPECT_DOUBLE_EQ(*getParameter(p, e.id), mid) << e.name;
    FlightParameters q;
    const auto bad = setParameter(q, e.id, e.max + 1.0 + std::abs(e.max));
    ASSERT_FALSE(bad.has_value()) << e.name;
    EXPECT_EQ(bad.error().code, ParamErrorCode::OutOfRange);
    EXPECT_EQ(bad.error().field, e.name);
    EXPECT_EQ(bad.error().id, e.id);
    EXPECT_DOUBLE_EQ(*getParameter(q, e.id), *getParameter(FlightParameters{}, e.id)) << "unchanged on error";
    EXPECT_EQ(setParameter(q, e.id, std::nan("")).error().code, ParamErrorCode::NotFinite);
    if (e.kind != ParamKind::Real) {
      EXPECT_EQ(setParameter(q, e.id, e.min + 0.5).error().code, ParamErrorCode::NotInteger);
    }
  }
  FlightParameters p;
  EXPECT_EQ(setParameter(p, 0x7777, 1.0).error().code, ParamErrorCode::UnknownId);
  EXPECT_EQ(setParameter(p, "no.such", 1.0).error().code, ParamErrorCode::UnknownId);
}

TEST(FlightParameters, ValidateNamesTheBadField) {
  FlightParameters p;
  p.control.kd_Nms[1] = -1.0;
  auto r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "control.kd.y");
  EXPECT_EQ(r.error().id, 0x0606);
  FlightParameters q;
  q.mode.nominalToDetumbleRate_radps = 0.02;  // below the 0.035 entry threshold: no hysteresis
  r = validate(q);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ParamErrorCode::Inconsistent);
  EXPECT_EQ(r.error().field, "mode.nominalToDetumbleRate");
  FlightParameters s;
  s.mode.safeBatteryExit = 0.1;
  EXPECT_EQ(validate(s).error().field, "mode.safeBatteryExit");
  EXPECT_STREQ(paramErrorCodeName(ParamErrorCode::Inconsistent), "inconsistent");
}

TEST(FlightParameters, FlightCoreSetParameterValidatesBeforeApplying) {
  auto core = FlightCore::create(FlightParameters{});
  ASSERT_TRUE(core.has_value());
  EXPECT_TRUE(core->setParameter(0x0602, 2e-4).has_value());
  EXPECT_DOUBLE_EQ(*core->getParameter(0x0602), 2e-4);
  // Cross-field rule: exit threshold below entry is refused and the old value kept.
  const auto r = core->setParameter(0x0105, 0.01);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ParamErrorCode::Inconsistent);
  EXPECT_DOUBLE_EQ(core->parameters().mode.nominalToDetumbleRate_radps, 0.087);
  FlightParameters bad;
  bad.actuator.maxDipole_Am2[0] = 0.0;
  const auto c = FlightCore::create(bad);
  ASSERT_FALSE(c.has_value());
  EXPECT_EQ(c.error().field, "actuator.maxDipole.x");
}

namespace {
void applyTable(const toml::table& t, const std::string& prefix, FlightParameters& p, int& count) {
  for (const auto& [k, node] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, name, p, count);
      continue;
    }
    const auto v = node.value<double>();
    ASSERT_TRUE(v.has_value()) << name;
    const auto r = setParameter(p, name, *v);
    ASSERT_TRUE(r.has_value()) << name << ": " << paramErrorCodeName(r.error().code);
    ++count;
  }
}
}  // namespace

TEST(FlightParameters, ShippedConfigFileUsesValidNamesAndEqualsDefaults) {
  const auto parsed = toml::parse_file(ADCS_FLIGHT_CONFIG_DIR "/jnanam.toml");
  FlightParameters p;
  int count = 0;
  applyTable(parsed, "", p, count);
  EXPECT_GT(count, 50);
  EXPECT_TRUE(validate(p).has_value());
  const FlightParameters d;
  for (const auto& e : parameterTable()) EXPECT_DOUBLE_EQ(e.get(p), e.get(d)) << e.name;
}

// docs/flight.md "Parameters" lists every entry of the table with its ID, name, unit, kind, range and
// default, and nothing else (values compared to 5 significant digits, as the doc prints them).
TEST(FlightParameters, DocsTableMatchesTheCode) {
  std::ifstream doc(ADCS_FLIGHT_CONFIG_DIR "/../../docs/flight.md");
  ASSERT_TRUE(doc.good());
  std::map<std::string, std::vector<std::string>> rows;  // "0x0101" -> cells
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("| 0x", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) {
      const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    if (cells.size() >= 7) rows[cells[0]] = cells;
  }
  const FlightParameters d;
  const auto close = [](const std::string& text, double v) {
    const double x = std::stod(text);
    return std::abs(x - v) <= 5e-5 * std::max(std::abs(v), 1e-300) || x == v;
  };
  std::set<std::string> seen;
  for (const auto& e : parameterTable()) {
    char id[8];
    std::snprintf(id, sizeof id, "0x%04X", e.id);
    seen.insert(id);
    const auto it = rows.find(id);
    ASSERT_NE(it, rows.end()) << id << " " << e.name << " is not in docs/flight.md";
    const auto& c = it->second;
    std::string quoted(1, '`');  // (not "`" + name: GCC 12 warns -Wrestrict on that)
    quoted.append(e.name).push_back('`');
    EXPECT_EQ(c[1], quoted) << id;
    EXPECT_EQ(c[2], std::string(e.unit)) << id;
    const char* kind = e.kind == ParamKind::Real ? "real" : e.kind == ParamKind::Integer ? "int" : "bool";
    EXPECT_EQ(c[3], kind) << id;
    EXPECT_TRUE(close(c[4], e.min)) << id << " min " << c[4];
    EXPECT_TRUE(close(c[5], e.max)) << id << " max " << c[5];
    EXPECT_TRUE(close(c[6], e.get(d))) << id << " default " << c[6];
  }
  for (const auto& [id, cells] : rows) {
    if (cells[1].rfind("`", 0) == 0 && cells[1].find('.') != std::string::npos && cells.size() == 7) {
      EXPECT_TRUE(seen.count(id)) << id << " is documented but not in the table";
    }
  }
}
