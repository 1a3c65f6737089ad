#include "adcs/bench/tools/run_data.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/ids.hpp"

namespace adcs::bench::tools {
namespace p = adcs::protocol;

namespace {
std::vector<std::string_view> splitCommas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = line.find(',', start);
    out.push_back(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool toDouble(std::string_view s, double& v) {
  s = trim(s);
  if (s == "nan" || s == "NaN") {
    v = std::nan("");
    return true;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && ptr == s.data() + s.size();
}
}  // namespace

tl::expected<std::vector<double>, std::string> CsvTable::column(const std::string& name) const {
  const auto it = index.find(name);
  if (it == index.end()) return tl::make_unexpected(fmt::format("{}: no column '{}'", path, name));
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[it->second]);
  return v;
}

tl::expected<CsvTable, std::string> readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", path));
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) return tl::make_unexpected(fmt::format("{}: empty file", path));
  for (auto c : splitCommas(line)) {
    t.index[std::string(trim(c))] = t.columns.size();
    t.columns.emplace_back(trim(c));
  }
  std::size_t lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (trim(line).empty()) continue;
    const auto f = splitCommas(line);
    if (f.size() != t.columns.size()) {
      return tl::make_unexpected(
          fmt::format("{}:{}: {} fields, the header has {}", path, lineNo, f.size(), t.columns.size()));
    }
    std::vector<double> row(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!toDouble(f[i], row[i])) {
        return tl::make_unexpected(fmt::format("{}:{}: bad number in column '{}'", path, lineNo, t.columns[i]));
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

tl::expected<BusTelemetry, std::string> readBusTelemetry(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", path));
  constexpr double kPeriod_s = static_cast<double>(p::kControlPeriod_ns) * 1e-9;
  BusTelemetry b;
  std::int64_t cycle = -1;
  TelemetryRow cur;
  bool curUsed = false;
  std::optional<p::AdcsAttitudeEstimate> pendingAttitude;
  auto flush = [&] {
    if (curUsed) b.cycles.push_back(cur);
    cur = TelemetryRow{};
    cur.t_s = static_cast<double>(cycle < 0 ? 0 : cycle) * kPeriod_s;
    curUsed = false;
  };
  std::string line;
  std::size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (trim(line).empty()) continue;
    auto parsed = p::parseFrameText(line);
    if (!parsed) {
      return tl::make_unexpected(
          fmt::format("{}:{}: not a candump -L line ({})", path, lineNo, p::toString(parsed.error())));
    }
    ++b.frames;
    const auto msg = p::decode(parsed->frame);
    if (!msg) {
      ++b.decodeErrors;
      continue;
    }
    if (const auto* sync = std::get_if<p::Sync>(&*msg)) {
      ++b.syncs;
      flush();
      ++cycle;
      cur.t_s = static_cast<double>(cycle) * kPeriod_s;
      cur.syncCounter = sync->counter;
      pendingAttitude.reset();
    } else if (const auto* att = std::get_if<p::AdcsAttitudeEstimate>(&*msg)) {
      // 0x190 has no SYNC counter: it belongs to the 0x290 of the same cycle that follows it
      // (docs/icd.md "Cycle association").
      pendingAttitude = *att;
    } else if (const auto* rate = std::get_if<p::AdcsRateEstimate>(&*msg)) {
      curUsed = true;
      cur.haveRate = true;
      cur.omega_BI_B_est = rate->omega_BI_B_radps;
      cur.mode = static_cast<int>(rate->mode);
      cur.eclipse = rate->eclipse;
      cur.estimateValid = rate->estimateValid;
      cur.controlActive = rate->controlActive;
      if (pendingAttitude && rate->syncCounter == cur.syncCounter) {
        cur.haveAttitude = true;
        cur.q_BI_est = pendingAttitude->q_BI;
      }
      pendingAttitude.reset();
    } else if (const auto* bias = std::get_if<p::AdcsGyroBias>(&*msg)) {
      curUsed = true;
      cur.haveBias = true;
      cur.gyroBias_B_radps = bias->gyroBias_B_radps;
    } else if (const auto* err = std::get_if<p::AdcsAttitudeError>(&*msg)) {
      curUsed = true;
      cur.haveAttitudeError = err->referenceValid;
      cur.attitudeError_B_rad = err->attitudeError_B_rad;
    } else if (const auto* rd = std::get_if<p::AdcsResidualDipole>(&*msg)) {
      curUsed = true;
      cur.haveResidualDipole = true;
      cur.residualDipole_B_Am2 = rd->dipole_B_Am2;
      cur.residualDipoleSigma_Am2 = rd->sigma_Am2;
      cur.residualEstimationEnabled = rd->estimationEnabled;
      cur.residualEstimateActive = rd->estimateActive;
    } else if (const auto* cmd = std::get_if<p::MtqCommand>(&*msg)) {
      curUsed = true;
      cur.haveDuty = true;
      for (std::size_t i = 0; i < 3; ++i) cur.duty[i] = cmd->enabled[i] ? cmd->duty[i] : 0.0;
    }
  }
  flush();
  return b;
}

tl::expected<ScenarioKeys, std::string> readScenarioKeys(const std::string& path) {
  ScenarioKeys k;
  if (!std::filesystem::exists(path)) return k;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return tl::make_unexpected(fmt::format("{}: {}", path, e.description()));
  }
  if (auto f = root["flight"]["orbit_frame"].value<std::string>()) {
    if (*f == "jnanam") {
      k.frame = OrbitFrame::Jnanam;
    } else if (*f == "pegasus") {
      k.frame = OrbitFrame::Pegasus;
    } else {
      return tl::make_unexpected(fmt::format("{}: flight.orbit_frame: '{}' is neither jnanam nor pegasus", path, *f));
    }
  }
  if (auto v = root["run"]["metrics_start_s"].value<double>()) k.metricsStart_s = *v;
  if (auto v = root["run"]["metrics_end_s"].value<double>()) k.metricsEnd_s = *v;
  if (auto v = root["run"]["metrics_from_nominal"].value<bool>()) k.metricsFromNominal = *v;
  return k;
}

tl::expected<ErrorSeries, std::string> errorSeries(const CsvTable& truth, const BusTelemetry& bus, OrbitFrame frame,
                                                   double maxEstimateAge_s) {
  static const char* kNeeded[] = {"t_s",        "q_BI_w",     "q_BI_x",     "q_BI_y",     "q_BI_z",
                                  "r_I_km_x",   "r_I_km_y",   "r_I_km_z",   "v_I_km_s_x", "v_I_km_s_y",
                                  "v_I_km_s_z", "sun_fraction"};
  std::vector<std::vector<double>> c;
  for (const char* n : kNeeded) {
    auto col = truth.column(n);
    if (!col) return tl::make_unexpected(col.error());
    c.push_back(std::move(*col));
  }
  ErrorSeries s;
  for (const auto& row : bus.cycles) {
    if (row.mode == static_cast<int>(p::AdcsMode::Nominal)) {
      s.nominalEntry_s = row.t_s;
      break;
    }
  }
  std::size_t est = 0;
  std::optional<std::size_t> lastEst;
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    const double t = c[0][i];
    const Quat q{c[1][i], c[2][i], c[3][i], c[4][i]};
    const Quat qRef = referenceAttitude(frame, {c[5][i], c[6][i], c[7][i]}, {c[8][i], c[9][i], c[10][i]});
    const bool sunlit = c[11][i] >= 0.5;
    s.performance.push_back({t, rotationVector(quatMultiply(q, quatConjugate(qRef))), sunlit});
    while (est < bus.cycles.size() && bus.cycles[est].t_s <= t + 1e-9) {
      if (bus.cycles[est].haveAttitude && bus.cycles[est].estimateValid) lastEst = est;
      ++est;
    }
    if (lastEst && t - bus.cycles[*lastEst].t_s <= maxEstimateAge_s) {
      const auto& qe = bus.cycles[*lastEst].q_BI_est;
      s.knowledge.push_back({t, rotationVector(quatMultiply(q, quatConjugate({qe[0], qe[1], qe[2], qe[3]}))), sunlit});
    }
  }
  return s;
}

}  // namespace adcs::bench::tools
