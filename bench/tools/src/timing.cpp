#include "adcs/bench/tools/timing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <sched.h>
#include <sys/utsname.h>

#include "adcs/bench/tools/error_metric.hpp"
#include "adcs/bench/json_writer.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/ids.hpp"

namespace adcs::bench::tools {
namespace p = adcs::protocol;

SeriesStats seriesStats(const std::vector<double>& v) {
  SeriesStats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min_us = *std::min_element(v.begin(), v.end());
  s.max_us = *std::max_element(v.begin(), v.end());
  s.p50_us = percentile(v, 0.5);
  s.p99_us = percentile(v, 0.99);
  s.p999_us = percentile(v, 0.999);
  double sum = 0.0;
  for (double x : v) {
    sum += x;
    ++s.histogram_1us[static_cast<std::int64_t>(std::floor(x))];
  }
  s.mean_us = sum / static_cast<double>(v.size());
  return s;
}

namespace {
bool isSensorFrame(std::uint32_t id) {
  return id == p::cob::kMagnetometer || id == p::cob::kGyroscope || id == p::cob::kImuTemperature ||
         id == p::cob::kSunSensorGroup0 || id == p::cob::kSunSensorGroup1 || id == p::cob::kSunSensorGroup2;
}
}  // namespace

TimingReport analyseTiming(const std::vector<p::transport::ReceivedFrame>& frames, const TimingOptions& o) {
  TimingReport r;
  r.frames = frames.size();
  const double T_ns = o.period_s * 1e9;
  std::vector<std::pair<std::int64_t, std::int64_t>> syncs;  // (k, t_ns)
  std::vector<double> periodErr, latency, burst;
  std::map<std::uint32_t, std::vector<std::int64_t>> times;
  std::optional<std::uint8_t> lastCounter;
  std::int64_t k = -1;
  std::int64_t syncTime = 0;
  bool answered = true;
  bool inCycle = false;
  std::int64_t lastSensor = 0;
  bool haveSensor = false;
  auto closeCycle = [&] {
    if (!inCycle) return;
    if (!answered) ++r.responseMissing;
    if (haveSensor) burst.push_back(static_cast<double>(lastSensor - syncTime) * 1e-3);
  };
  for (const auto& rf : frames) {
    const auto& f = rf.frame;
    if (f.error || f.extended) continue;
    times[f.id].push_back(rf.timestamp_ns);
    const auto msg = p::decode(f);
    if (!msg) continue;
    if (const auto* s = std::get_if<p::Sync>(&*msg)) {
      ++r.syncs;
      if (lastCounter) {
        // Forward distance on the 1..240 ring.
        const int d = (static_cast<int>(s->counter) - static_cast<int>(*lastCounter) + 240) % 240;
        if (d == 0) {
          ++r.syncRepeated;
          continue;
        }
        if (d >= 120) {
          ++r.syncOutOfOrder;
          continue;
        }
        r.syncMissing += static_cast<std::uint64_t>(d - 1);
        closeCycle();
        k += d;
        if (d == 1 && !syncs.empty()) periodErr.push_back((static_cast<double>(rf.timestamp_ns - syncs.back().second) - T_ns) * 1e-3);
      } else {
        k = 0;
      }
      lastCounter = s->counter;
      syncs.emplace_back(k, rf.timestamp_ns);
      syncTime = rf.timestamp_ns;
      answered = false;
      inCycle = true;
      haveSensor = false;
    } else if (const auto* c = std::get_if<p::MtqCommand>(&*msg)) {
      if (!inCycle) continue;
      if (c->syncCounter != *lastCounter) {
        ++r.responseStale;
        continue;
      }
      if (answered) continue;  // a second command in the cycle
      answered = true;
      ++r.responses;
      const double l = static_cast<double>(rf.timestamp_ns - syncTime) * 1e-3;
      latency.push_back(l);
      if (l > o.deadline_s * 1e6) ++r.responseLate;
    } else if (inCycle && isSensorFrame(f.id)) {
      lastSensor = rf.timestamp_ns;
      haveSensor = true;
    }
  }
  // The last cycle has no next SYNC to bound it (a live capture stops at that SYNC, a log may end inside the
  // cycle): its answer counts if it came, its absence does not.
  answered = true;
  closeCycle();
  // Lateness against the absolute schedule, referenced to the earliest SYNC.
  if (!syncs.empty()) {
    std::vector<double> raw;
    for (const auto& [kk, t] : syncs) raw.push_back(static_cast<double>(t - syncs.front().second) - static_cast<double>(kk) * T_ns);
    const double m = *std::min_element(raw.begin(), raw.end());
    for (double& x : raw) x = (x - m) * 1e-3;
    r.syncLateness = seriesStats(raw);
  }
  r.syncPeriodError = seriesStats(periodErr);
  r.responseLatency = seriesStats(latency);
  r.sensorBurst = seriesStats(burst);
  for (const auto& [id, ts] : times) {
    if (ts.size() < 3) continue;
    std::vector<double> d;
    for (std::size_t i = 1; i < ts.size(); ++i) d.push_back(static_cast<double>(ts[i] - ts[i - 1]) * 1e-3);
    const double med = percentile(d, 0.5);
    for (double& x : d) x -= med;
    r.jitterById[id] = seriesStats(d);
  }
  return r;
}

namespace {
std::string statsLine(const char* name, const SeriesStats& s) {
  if (s.n == 0) return fmt::format("  {:<26} (no samples)\n", name);
  return fmt::format("  {:<26} n {:>7}  min {:>10.1f}  p50 {:>10.1f}  p99 {:>10.1f}  p99.9 {:>10.1f}  max {:>10.1f} us\n",
                     name, s.n, s.min_us, s.p50_us, s.p99_us, s.p999_us, s.max_us);
}
Json statsJson(const SeriesStats& s) {
  return Json{{"n", s.n},           {"min_us", s.min_us}, {"p50_us", s.p50_us}, {"p99_us", s.p99_us},
              {"p999_us", s.p999_us}, {"max_us", s.max_us}, {"mean_us", s.mean_us}};
}
std::string firstLine(const char* path, const char* key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (key == nullptr || line.rfind(key, 0) == 0) return line;
  }
  return {};
}
std::string cpuModel() {
  std::string l = firstLine("/proc/cpuinfo", "model name");
  const auto c = l.find(':');
  return c == std::string::npos ? std::string("unknown") : l.substr(c + 2);
}
std::string kernel() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return fmt::format("{} {} {}", u.sysname, u.release, u.machine);
}
std::string policy() {
  switch (sched_getscheduler(0)) {
    case SCHED_FIFO: return "SCHED_FIFO";
    case SCHED_RR: return "SCHED_RR";
    case SCHED_OTHER: return "SCHED_OTHER";
    case SCHED_BATCH: return "SCHED_BATCH";
    case SCHED_IDLE: return "SCHED_IDLE";
    default: return "unknown";
  }
}
}  // namespace

std::string environmentText() {
  return fmt::format("environment: {}; {} x {}; analysis process {}; load {}\n", kernel(),
                     std::thread::hardware_concurrency(), cpuModel(), policy(), firstLine("/proc/loadavg", nullptr));
}

std::string environmentJson() {
  const Json env{{"kernel", kernel()},
                 {"cpus", std::thread::hardware_concurrency()},
                 {"cpu_model", cpuModel()},
                 {"sched_policy", policy()},
                 {"loadavg", firstLine("/proc/loadavg", nullptr)}};
  return env.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string formatTiming(const TimingReport& r, const std::string& environment) {
  std::string out = environment;
  out += fmt::format("timing: {} frames, {} SYNCs ({} missing, {} repeated, {} out of order); {} responses "
                     "({} missing, {} late, {} stale)\n",
                     r.frames, r.syncs, r.syncMissing, r.syncRepeated, r.syncOutOfOrder, r.responses, r.responseMissing,
                     r.responseLate, r.responseStale);
  out += statsLine("SYNC lateness", r.syncLateness);
  out += statsLine("SYNC period error", r.syncPeriodError);
  out += statsLine("fsw latency SYNC->0x213", r.responseLatency);
  out += statsLine("sensor burst SYNC->last", r.sensorBurst);
  for (const auto& [id, s] : r.jitterById) {
    const std::string name = fmt::format("jitter {:03X} {}", id, p::messageName(id));
    out += statsLine(name.c_str(), s);
  }
  return out;
}

std::string timingJson(const TimingReport& r, const std::string& env) {
  Json out = Json::object();
  const Json e = Json::parse(env, nullptr, false);
  out["environment"] = e.is_discarded() ? Json() : e;
  out["frames"] = r.frames;
  out["syncs"] = r.syncs;
  out["sync_missing"] = r.syncMissing;
  out["sync_repeated"] = r.syncRepeated;
  out["sync_out_of_order"] = r.syncOutOfOrder;
  out["responses"] = r.responses;
  out["response_missing"] = r.responseMissing;
  out["response_late"] = r.responseLate;
  out["response_stale"] = r.responseStale;
  out["sync_lateness"] = statsJson(r.syncLateness);
  out["sync_period_error"] = statsJson(r.syncPeriodError);
  out["response_latency"] = statsJson(r.responseLatency);
  out["sensor_burst"] = statsJson(r.sensorBurst);
  Json& jitter = out["jitter"];
  jitter = Json::object();
  for (const auto& [id, s] : r.jitterById) jitter[fmt::format("{:03X}", id)] = statsJson(s);
  return dumpJson(out) + "\n";
}

}  // namespace adcs::bench::tools
