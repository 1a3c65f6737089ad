// Dispersion schema, sampling statistics and per-run scenarios (bench/campaign, issue 7).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/campaign/dispersions.hpp"
#include "adcs/bench/campaign/seeds.hpp"
#include "adcs/daemon/run_config.hpp"

namespace c = adcs::bench::campaign;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("adcs_campaign_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A scenario next to the shipped ones (so its relative parameters_file resolves) with a [dispersions] table.
fs::path writeScenario(const fs::path& dir, const std::string& dispersions, const std::string& extra = "") {
  const fs::path p = dir / "scenario.toml";
  std::ofstream out(p);
  out << "seed = 5\n"
         "[run]\nduration_s = 300.0\n"
         "[spacecraft]\nname = \"jnanam\"\n"
         "[initial]\nq_BI = [1.0, 0.0, 0.0, 0.0]\nomega_BI_B_rad_s = [0.1, -0.2, 0.3]\n"
         "[flight]\norbit_frame = \"jnanam\"\nparameters_file = \""
      << ADCS_SOURCE_DIR << "/config/flight/jnanam.toml\"\n"
      << "[flight.parameters]\n\"mode.startInDetumbling\" = 1\n"
      << extra << "[dispersions]\n"
      << dispersions;
  return p;
}

c::ScenarioBase loadBase(const fs::path& p) {
  auto b = c::loadScenarioBase(p, ADCS_SPACECRAFT_DIR);
  EXPECT_TRUE(b) << (b ? "" : b.error());
  return *b;
}

struct Moments {
  double mean = 0, var = 0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  for (const double x : v) m.var += (x - m.mean) * (x - m.mean);
  m.var /= static_cast<double>(v.size() - 1);
  return m;
}

}  // namespace

TEST(CampaignSeeds, DerivedSeedsAreDistinctReproducibleAndNonNegative) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    const auto s = c::runSeed(42, i);
    EXPECT_EQ(s, c::runSeed(42, i));
    EXPECT_LT(s, 1ULL << 63U);  // a valid TOML integer and plant seed
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 1000U);
  EXPECT_NE(c::runSeed(42, 0), c::runSeed(43, 0));
}

TEST(CampaignSeeds, UniformAndNormalDrawsHaveTheirMoments) {
  c::Draws d(123);
  std::vector<double> u, n;
  for (int i = 0; i < 200000; ++i) u.push_back(d.uniform01());
  for (int i = 0; i < 200000; ++i) n.push_back(d.normal());
  const auto mu = moments(u), mn = moments(n);
  // Standard errors: uniform mean 0.29/sqrt(N) = 6.5e-4; normal mean 2.2e-3, variance 3.2e-3.
  EXPECT_NEAR(mu.mean, 0.5, 4e-3);
  EXPECT_NEAR(mu.var, 1.0 / 12.0, 1e-3);
  EXPECT_NEAR(mn.mean, 0.0, 1.2e-2);
  EXPECT_NEAR(mn.var, 1.0, 1.6e-2);
  EXPECT_GE(*std::min_element(u.begin(), u.end()), 0.0);
  EXPECT_LT(*std::max_element(u.begin(), u.end()), 1.0);
  // P(|z| > 1.96) = 5 %.
  const auto tail = std::count_if(n.begin(), n.end(), [](double z) { return std::abs(z) > 1.959964; });
  EXPECT_NEAR(static_cast<double>(tail) / 200000.0, 0.05, 3e-3);
}

TEST(CampaignDispersions, SamplesHaveTheDeclaredStatistics) {
  const auto dir = tempDir("stats");
  const auto p = writeScenario(dir,
                               "\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = [0.01, 0.02, 0.03], mean = [0.0, 0.0, 0.005] }\n"
                               "\"disturbances.residual_dipole_const_Am2\" = { dist = \"uniform\", low = -0.01, high = 0.03 }\n"
                               "\"sensors.magnetometer.noise_sigma_T\" = { dist = \"normal\", sigma = 0.1, apply = \"scale\" }\n"
                               "\"initial.q_BI\" = { dist = \"rotation\", sigma_deg = 5.0 }\n");
  const auto base = loadBase(p);
  auto disp = c::parseDispersions(base);
  ASSERT_TRUE(disp) << disp.error();
  ASSERT_EQ(disp->size(), 4U);
  // Sorted by key: the order of the draws and of the report.
  EXPECT_EQ((*disp)[0].key, "disturbances.residual_dipole_const_Am2");
  EXPECT_EQ((*disp)[1].key, "initial.omega_BI_B_rad_s");
  EXPECT_EQ((*disp)[2].key, "initial.q_BI");
  EXPECT_EQ((*disp)[3].key, "sensors.magnetometer.noise_sigma_T");
  // Nominal values: the scenario's omega, the spacecraft file's dipole and noise (not in the scenario).
  EXPECT_DOUBLE_EQ((*disp)[1].nominal[1], -0.2);
  EXPECT_EQ((*disp)[0].nominal.size(), 3U);
  EXPECT_TRUE((*disp)[3].scalar);
  const double noise0 = (*disp)[3].nominal[0];
  EXPECT_GT(noise0, 0.0);

  constexpr int kN = 20000;
  std::vector<std::vector<double>> omega(3), dipole(3), noise(1), angle(1), rotAxis(3);
  for (int i = 0; i < kN; ++i) {
    const auto seed = c::runSeed(9, static_cast<std::uint64_t>(i));
    const auto draws = c::drawSample(*disp, seed);
    c::RunScenarioOptions ro;
    auto run = c::makeRunScenario(base, *disp, draws, seed, ro, dir / "craft.toml");
    ASSERT_TRUE(run) << run.error();
    const auto& a = run->applied;
    for (std::size_t k = 0; k < 3; ++k) {
      dipole[k].push_back(a[0].value[k]);
      omega[k].push_back(a[1].value[k]);
      rotAxis[k].push_back(a[2].draw[k]);
    }
    noise[0].push_back(a[3].value[0]);
    // The rotation between the nominal identity and the dispersed q_BI.
    angle[0].push_back(2.0 * std::acos(std::min(1.0, std::abs(a[2].value[0]))));
    if (i == 0) {
      // The per-run table holds exactly the applied values and the run seed.
      const auto* arr = run->scenario["initial"]["omega_BI_B_rad_s"].as_array();
      ASSERT_NE(arr, nullptr);
      EXPECT_DOUBLE_EQ((*arr)[2].value<double>().value(), a[1].value[2]);
      EXPECT_EQ(run->scenario["seed"].value<std::int64_t>().value(), static_cast<std::int64_t>(seed));
      EXPECT_FALSE(run->scenario.contains("dispersions"));
    }
  }
  const double sigmas[3] = {0.01, 0.02, 0.03};
  const double means[3] = {0.1, -0.2, 0.305};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto m = moments(omega[k]);
    EXPECT_NEAR(m.mean, means[k], 4.0 * sigmas[k] / std::sqrt(kN));
    EXPECT_NEAR(std::sqrt(m.var), sigmas[k], 0.03 * sigmas[k]);
    const auto d = moments(dipole[k]);
    const double nominal = (*disp)[0].nominal[k];
    EXPECT_NEAR(d.mean, nominal + 0.01, 4.0 * 0.04 / std::sqrt(12.0 * kN));
    EXPECT_NEAR(d.var, 0.04 * 0.04 / 12.0, 0.04 * 0.04 / 12.0 * 0.04);
    EXPECT_GE(*std::min_element(dipole[k].begin(), dipole[k].end()), nominal - 0.01);
    EXPECT_LE(*std::max_element(dipole[k].begin(), dipole[k].end()), nominal + 0.03);
    // Rotation vector components ~ N(0, 5 deg).
    const auto r = moments(rotAxis[k]);
    EXPECT_NEAR(std::sqrt(r.var), 5.0 * M_PI / 180.0, 0.03 * 5.0 * M_PI / 180.0);
  }
  // scale: noise = nominal (1 + N(0, 0.1)).
  const auto mn = moments(noise[0]);
  EXPECT_NEAR(mn.mean, noise0, 4.0 * 0.1 * noise0 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(mn.var), 0.1 * noise0, 0.03 * 0.1 * noise0);
  // The angle of a rotation vector with iid N(0, s) components is Maxwell distributed: mean 2 s sqrt(2/pi).
  const double s = 5.0 * M_PI / 180.0;
  EXPECT_NEAR(moments(angle[0]).mean, 2.0 * s * std::sqrt(2.0 / M_PI), 0.01 * s);
  fs::remove_all(dir);
}

TEST(CampaignDispersions, DrawsAreReproducibleAndPerKeyIndependent) {
  const auto dir = tempDir("repro");
  const auto p1 = writeScenario(dir, "\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 0.01 }\n");
  const auto b1 = loadBase(p1);
  const auto d1 = c::parseDispersions(b1);
  ASSERT_TRUE(d1);
  const auto a = c::drawSample(*d1, 77), b = c::drawSample(*d1, 77), other = c::drawSample(*d1, 78);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  // Adding a second dispersion does not change the first key's draws.
  const auto p2 = writeScenario(dir, "\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 0.01 }\n"
                                     "\"environment.solar_flux_W_m2\" = { dist = \"uniform\", low = -5.0, high = 5.0 }\n");
  const auto b2 = loadBase(p2);
  const auto d2 = c::parseDispersions(b2);
  ASSERT_TRUE(d2);
  ASSERT_EQ((*d2)[1].key, "initial.omega_BI_B_rad_s");
  EXPECT_EQ(c::drawSample(*d2, 77)[1], a[0]);
  fs::remove_all(dir);
}

TEST(CampaignDispersions, SchemaErrorsNameTheKey) {
  const auto dir = tempDir("errors");
  const auto err = [&](const std::string& table) {
    const auto base = loadBase(writeScenario(dir, table));
    auto d = c::parseDispersions(base);
    EXPECT_FALSE(d) << table;
    return d ? std::string() : d.error();
  };
  EXPECT_NE(err("\"initial.omega\" = { dist = \"normal\", sigma = 1.0 }\n").find("initial.omega\": unknown key"), std::string::npos);
  EXPECT_NE(err("\"sensors.magnetometer.noise_sigma\" = { dist = \"normal\", sigma = 1.0 }\n").find("unknown key"), std::string::npos);
  EXPECT_NE(err("\"run.duration_s\" = { dist = \"normal\", sigma = 1.0 }\n").find("unknown key"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"gauss\", sigma = 1.0 }\n").find("'gauss' is not normal, uniform or rotation"),
            std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\" }\n").find("sigma: missing"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = -1.0 }\n").find("must be >= 0"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = [1.0, 2.0] }\n").find("has 2 values"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"uniform\", low = 1.0, high = 0.0 }\n").find("high: must be >= low"),
            std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 1.0, spread = 2 }\n").find("spread: unknown field"),
            std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 1.0, low = 2.0 }\n").find("not a parameter"), std::string::npos);
  EXPECT_NE(err("\"initial.q_BI\" = { dist = \"normal\", sigma = 1.0 }\n").find("rotation"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"rotation\", sigma_deg = 1.0 }\n").find("initial.q_BI only"), std::string::npos);
  EXPECT_NE(err("\"mass.inertia_kg_m2\" = { dist = \"normal\", sigma = 0.1 }\n").find("apply = \"scale\""), std::string::npos);
  EXPECT_NE(err("\"sensors.sun.photodiodes_per_panel\" = { dist = \"normal\", sigma = 1.0 }\n").find("integer"), std::string::npos);
  EXPECT_NE(err("\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 1.0, apply = \"mul\" }\n").find("apply"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CampaignDispersions, PerRunScenarioLoadsWithTheRunConfigReader) {
  const auto dir = tempDir("load");
  const auto p = writeScenario(dir,
                               "\"initial.omega_BI_B_rad_s\" = { dist = \"normal\", sigma = 0.01 }\n"
                               "\"initial.q_BI\" = { dist = \"rotation\", sigma_deg = 10.0 }\n"
                               "\"epoch.utc\" = { dist = \"uniform\", low = 0.0, high = 5668.0 }\n"
                               "\"mass.inertia_kg_m2\" = { dist = \"normal\", sigma = 0.05, apply = \"scale\" }\n",
                               "[[obc.command]]\nt_s = 0.0\naction = \"upload-tle\"\n[[obc.command]]\nt_s = 250.0\naction = \"mode\"\nvalue = \"nominal\"\n");
  // The base scenario with its [dispersions] table is a valid scenario for the run (run_config accepts it).
  ASSERT_TRUE(adcs::daemon::loadScenarioTables(p)) << adcs::daemon::loadScenarioTables(p).error().message;
  const auto base = loadBase(p);
  auto disp = c::parseDispersions(base);
  ASSERT_TRUE(disp) << disp.error();
  const auto seed = c::runSeed(3, 1);
  c::RunScenarioOptions ro;
  ro.name = "x-run-001";
  ro.duration_s = 200.0;
  const fs::path out = dir / "runs" / "run-001.toml", craft = dir / "runs" / "run-001-spacecraft.toml";
  auto run = c::makeRunScenario(base, *disp, c::drawSample(*disp, seed), seed, ro, craft);
  ASSERT_TRUE(run) << run.error();
  ASSERT_TRUE(c::writeRunScenario(*run, out, craft, "# test\n"));
  auto tables = adcs::daemon::loadScenarioTables(out);
  ASSERT_TRUE(tables) << tables.error().message;
  EXPECT_EQ(tables->run.name, "x-run-001");
  EXPECT_DOUBLE_EQ(tables->run.duration_s, 200.0);
  ASSERT_EQ(tables->obc.commands.size(), 1U);  // the command at 250 s is after the shortened end
  EXPECT_TRUE(fs::path(tables->flight.parametersFile).is_absolute());
  EXPECT_EQ(tables->flight.parameters.at("mode.startInDetumbling"), 1.0);

  // Reading the written file back gives the applied values bit for bit (toml++ round-trips doubles).
  const auto back = toml::parse_file(out.string());
  for (const auto& a : run->applied) {
    if (a.key == "initial.omega_BI_B_rad_s") {
      for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(back["initial"]["omega_BI_B_rad_s"][k].value<double>().value(), a.value[k]);
    }
    if (a.key == "initial.q_BI") {
      double n2 = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(back["initial"]["q_BI"][k].value<double>().value(), a.value[k]);
        n2 += a.value[k] * a.value[k];
      }
      EXPECT_NEAR(n2, 1.0, 1e-15);
    }
    if (a.key == "epoch.utc") {
      // TLE epoch 2023-07-02 00:00 UTC + the offset (ms).
      const double off = a.value[0];
      EXPECT_GE(off, 0.0);
      EXPECT_LE(off, 5668.0);
      const auto text = back["epoch"]["utc"].value<std::string>().value();
      EXPECT_EQ(text, a.text);
      const int h = static_cast<int>(off / 3600.0), m = static_cast<int>(std::fmod(off, 3600.0) / 60.0);
      EXPECT_EQ(text.substr(0, 16), fmt::format("2023-07-02T{:02}:{:02}", h, m)) << text << " offset " << off;
    }
    if (a.key == "mass.inertia_kg_m2") {
      const auto craftBack = toml::parse_file(craft.string());
      for (std::size_t k = 0; k < 3; ++k) {
        const double j = craftBack["mass"]["inertia_kg_m2"][k][k].value<double>().value();
        EXPECT_NEAR(j, 2.1666666666666667e-3 * (1.0 + a.draw[k]), 1e-18);
      }
    }
  }
  EXPECT_EQ(back["seed"].value<std::int64_t>().value(), static_cast<std::int64_t>(seed));
  EXPECT_EQ(fs::path(back["spacecraft"]["file"].value<std::string>().value()), fs::absolute(craft));
  fs::remove_all(dir);
}
