// JSON reader, distributions, gain mapping and the penalty of bench/campaign.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <toml++/toml.h>

#include "adcs/bench/campaign/json_reader.hpp"
#include "adcs/bench/campaign/run_summary.hpp"
#include "adcs/bench/campaign/tune.hpp"

namespace c = adcs::bench::campaign;

TEST(CampaignJson, ParsesTheHarnessMetricsLayout) {
  const auto v = c::parseJson(R"({"completed": true, "detumble_end_s": null, "nominal_entry_s": 12.5,
      "pointing": {"sunlit": {"samples": 3, "ape_mean_deg": 1.5e1, "ape_axis_mean_deg": {"x": -2, "y": 0.25, "z": 3E-1}}},
      "list": [1, "a\"b\u00e9", false, {}], "failure": "x\ny"})");
  ASSERT_TRUE(v) << v.error();
  EXPECT_EQ(v->numberAt("nominal_entry_s"), 12.5);
  EXPECT_EQ(v->numberAt("detumble_end_s"), std::nullopt);
  EXPECT_EQ(v->numberAt("pointing.sunlit.ape_mean_deg"), 15.0);
  EXPECT_EQ(v->numberAt("pointing.sunlit.ape_axis_mean_deg.x"), -2.0);
  EXPECT_EQ(v->numberAt("pointing.sunlit.ape_axis_mean_deg.z"), 0.3);
  EXPECT_EQ(v->find("list")->array[1].string, "a\"b\xC3\xA9");
  EXPECT_EQ(v->find("failure")->string, "x\ny");
  EXPECT_EQ(v->numberAt("pointing.eclipse.ape_mean_deg"), std::nullopt);
  for (const char* bad : {"{", "{\"a\" 1}", "[1,]", "{\"a\": tru}", "\"abc", "1 2", "{\"a\": -}"}) {
    EXPECT_FALSE(c::parseJson(bad)) << bad;
  }
}

TEST(CampaignSummary, DistributionMatchesHandComputedPercentiles) {
  // 1..20: type-7 p5 = 1 + 0.05 * 19 = 1.95, median 10.5, p95 = 19.05.
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  const auto d = c::distributionOf(v);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->n, 20U);
  EXPECT_DOUBLE_EQ(d->min, 1.0);
  EXPECT_DOUBLE_EQ(d->max, 20.0);
  EXPECT_NEAR(d->p5, 1.95, 1e-12);
  EXPECT_NEAR(d->p50, 10.5, 1e-12);
  EXPECT_NEAR(d->p95, 19.05, 1e-12);
  EXPECT_DOUBLE_EQ(d->mean, 10.5);
  EXPECT_FALSE(c::distributionOf({}));
  const auto one = c::distributionOf({4.0});
  EXPECT_DOUBLE_EQ(one->p5, 4.0);
  EXPECT_DOUBLE_EQ(one->p95, 4.0);
}

TEST(CampaignSummary, ReadsRunMetricValues) {
  const auto p = std::filesystem::temp_directory_path() / ("adcs_campaign_metrics_" + std::to_string(::getpid()) + ".json");
  std::ofstream(p) << R"({"completed": false, "failure": "adcs-fsw died", "detumble_end_s": 812.0, "nominal_entry_s": null,
    "pointing": {"sunlit": {"samples": 10, "ape_mean_deg": 2.0, "ape_axis_mean_deg": {"x": 1, "y": 2, "z": 3}, "ake_mean_deg": 0.5},
                 "eclipse": {"samples": 0, "ape_mean_deg": null, "ake_mean_deg": null}}})";
  const auto m = c::readRunMetricValues(p.string());
  ASSERT_TRUE(m) << m.error();
  EXPECT_FALSE(m->completed);
  EXPECT_EQ(m->failure, "adcs-fsw died");
  EXPECT_EQ(m->values[static_cast<std::size_t>(c::campaignMetricIndex("detumble_end_s"))], 812.0);
  EXPECT_EQ(m->values[static_cast<std::size_t>(c::campaignMetricIndex("nominal_entry_s"))], std::nullopt);
  EXPECT_EQ(m->values[static_cast<std::size_t>(c::campaignMetricIndex("ape_sunlit_deg"))], 2.0);
  EXPECT_EQ(m->values[static_cast<std::size_t>(c::campaignMetricIndex("ake_sunlit_deg"))], 0.5);
  EXPECT_EQ(m->values[static_cast<std::size_t>(c::campaignMetricIndex("ape_eclipse_deg"))], std::nullopt);
  EXPECT_EQ(m->apeSunlitAxis_deg[2], 3.0);
  EXPECT_EQ(c::campaignMetricIndex("pointing.sunlit.ape_mean_deg"), c::campaignMetricIndex("ape_sunlit_deg"));
  EXPECT_EQ(c::campaignMetricIndex("ape"), -1);
  std::filesystem::remove(p);
}

TEST(CampaignTune, GainsAreTheDocumentsBaseTimesTheMultipliers) {
  // The seed's tuned values: Kp = 1e-5 diag(17, 161, 139), Kd = 1e-4 diag(152, 117, 142).
  const auto g = c::gainValues({17, 161, 139, 152, 117, 142}, c::GainBases{});
  EXPECT_DOUBLE_EQ(g[0], 17e-5);
  EXPECT_DOUBLE_EQ(g[2], 139e-5);
  EXPECT_DOUBLE_EQ(g[3], 152e-4);
  EXPECT_DOUBLE_EQ(g[5], 142e-4);
  EXPECT_STREQ(c::kGainParameters[0], "control.kp.x");
  EXPECT_STREQ(c::kGainParameters[5], "control.kd.z");
}

TEST(CampaignTune, PenaltyOnlyAboveThePerAxisLimit) {
  EXPECT_DOUBLE_EQ(c::penalisedObjective(5.0, {3.0, 19.9, 20.0}, 20.0, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(c::penalisedObjective(30.0, {25.0, 10.0, 21.0}, 20.0, 10.0), 30.0 + 10.0 * 6.0);
}

TEST(CampaignTune, ParameterFileKeepsTheBaseAndReplacesTheGains) {
  const auto p = std::filesystem::temp_directory_path() / ("adcs_campaign_params_" + std::to_string(::getpid()) + ".toml");
  const std::array<double, 6> gains{1.7e-4, 1.61e-3, 1.39e-3, 1.52e-2, 1.17e-2, 1.42e-2};
  ASSERT_TRUE(c::writeGainParameterFile(p.string(), ADCS_SOURCE_DIR "/config/flight/jnanam.toml", gains, "# test\n"));
  const auto t = toml::parse_file(p.string());
  EXPECT_EQ(t["control"]["kp"]["x"].value<double>(), 1.7e-4);
  EXPECT_EQ(t["control"]["kd"]["z"].value<double>(), 1.42e-2);
  EXPECT_EQ(t["control"]["eclipseKdScale"].value<double>(), 2.0);     // from the base file
  EXPECT_EQ(t["mode"]["detumbleToNominalRate"].value<double>(), 0.035);
  std::filesystem::remove(p);
}
