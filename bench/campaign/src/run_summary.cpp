#include "adcs/bench/campaign/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "adcs/bench/campaign/json_reader.hpp"

namespace adcs::bench::campaign {

tl::expected<RunMetricValues, std::string> readRunMetricValues(const std::string& path) {
  auto doc = readJsonFile(path);
  if (!doc) return tl::unexpected(doc.error());
  RunMetricValues r;
  if (const JsonValue* c = doc->find("completed"); c && c->kind == JsonValue::Kind::Bool) r.completed = c->boolean;
  if (const JsonValue* f = doc->find("failure"); f && f->kind == JsonValue::Kind::String) r.failure = f->string;
  for (std::size_t i = 0; i < kCampaignMetrics.size(); ++i) r.values[i] = doc->numberAt(kCampaignMetrics[i].path);
  const char* axes[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    r.apeSunlitAxis_deg[i] = doc->numberAt(std::string("pointing.sunlit.ape_axis_mean_deg.") + axes[i]);
  }
  r.sunlitSamples = static_cast<std::size_t>(doc->numberAt("pointing.sunlit.samples").value_or(0.0));
  // An empty window has axis means written as 0 but no mean: treat them as missing.
  if (r.sunlitSamples == 0) r.apeSunlitAxis_deg = {};
  return r;
}

int campaignMetricIndex(const std::string& name) {
  for (std::size_t i = 0; i < kCampaignMetrics.size(); ++i) {
    if (name == kCampaignMetrics[i].name || name == kCampaignMetrics[i].path) return static_cast<int>(i);
  }
  return -1;
}

double percentileSorted(const std::vector<double>& s, double q) {
  if (s.empty()) return std::nan("");
  const double h = q * static_cast<double>(s.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

std::optional<SampleStats> distributionOf(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  SampleStats d;
  d.n = v.size();
  d.min = v.front();
  d.max = v.back();
  d.p5 = percentileSorted(v, 0.05);
  d.p50 = percentileSorted(v, 0.50);
  d.p95 = percentileSorted(v, 0.95);
  d.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return d;
}

}  // namespace adcs::bench::campaign
