#include "adcs/bench/campaign/run_pool.hpp"

#include "adcs/bench/host.hpp"

#include <arpa/inet.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <netinet/in.h>
#include <optional>
#include <set>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

namespace adcs::bench::campaign {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
std::atomic<int> gSignal{0};
void onSignal(int sig) { gSignal.store(sig); }

std::string duration(double s) { return formatDuration(s); }

void drawBar(const std::string& label, std::size_t done, std::size_t total, std::size_t failed, std::size_t running,
             double elapsed) {
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = total ? kWidth * done / total : kWidth;
  const double eta = done ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : -1.0;
  std::fprintf(stderr, "\r  [%s%s] %zu/%zu %s, %zu failed, %zu running, elapsed %s, ETA %s   ",
               std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done, total, label.c_str(),
               failed, running, duration(elapsed).c_str(), done ? duration(eta).c_str() : "--");
  std::fflush(stderr);
}
}  // namespace


InterruptCatcher::InterruptCatcher() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &oldInt_);
  sigaction(SIGTERM, &sa, &oldTerm_);
  gSignal.store(0);
}

InterruptCatcher::~InterruptCatcher() {
  sigaction(SIGINT, &oldInt_, nullptr);
  sigaction(SIGTERM, &oldTerm_, nullptr);
}

bool InterruptCatcher::caught() const { return gSignal.load() != 0; }

std::string formatDuration(double s) {
  if (!(s >= 0.0) || s > 1e7) return "--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

std::vector<std::string> runArguments(const RunJob& job, const PoolOptions& o, const std::string& bus) {
  std::vector<std::string> a{"run", job.scenario, "--bus", bus, "--clock", o.clock, "--out", job.outDir, "--quiet"};
  if (!o.plantdPath.empty()) a.insert(a.end(), {"--plantd", o.plantdPath});
  if (!o.fswPath.empty()) a.insert(a.end(), {"--fsw", o.fswPath});
  return a;
}

PoolResult runJobs(const std::vector<RunJob>& jobs, const PoolOptions& o,
                   const std::function<void(std::size_t, const JobOutcome&)>& onDone) {
  PoolResult result;
  result.outcomes.resize(jobs.size());
  // Default: this very executable through the kernel's link, so the runs use the same binary even when a
  // rebuild replaces the file on disk during a long campaign (the link then reads ".../adcs-bench (deleted)").
  const std::string exe = !o.benchExe.empty() ? o.benchExe : (::access("/proc/self/exe", X_OK) == 0 ? "/proc/self/exe" : selfExecutable("adcs-bench"));
  const std::size_t parallel = static_cast<std::size_t>(std::max(1, o.jobs));

  const InterruptCatcher interrupts;

  struct Running {
    std::size_t index;
    int block;
    ChildProcess child;
    double start;
  };
  std::vector<Running> running;
  std::set<int> heldBlocks;
  // The block search starts at a PID-chosen offset so two pools started together rarely probe the
  // same block first (the probe and the child's bind are not atomic).
  int nextBlock = static_cast<int>(::getpid() % std::max(1, o.blocks));
  const auto takeBlock = [&]() -> int {
    for (int i = 0; i < o.blocks; ++i) {
      const int b = (nextBlock + i) % o.blocks;
      if (heldBlocks.count(b)) continue;
      if (udpBlockFree(static_cast<std::uint16_t>(o.firstPort + 16 * b))) {
        nextBlock = (b + 1) % o.blocks;
        heldBlocks.insert(b);
        return b;
      }
    }
    return -1;
  };

  std::size_t next = 0, done = 0, failed = 0;
  const double t0 = monotonic_s();
  double lastDraw = -1.0;
  const auto finish = [&](std::size_t idx) {
    ++done;
    if (!result.outcomes[idx].ok()) ++failed;
    if (onDone) onDone(idx, result.outcomes[idx]);
  };
  while (done < jobs.size()) {
    if (interrupts.caught()) {
      result.interrupted = true;
      break;
    }
    while (running.size() < parallel && next < jobs.size()) {
      const std::size_t idx = next++;
      JobOutcome& out = result.outcomes[idx];
      std::error_code ec;
      fs::create_directories(jobs[idx].outDir, ec);
      out.logPath = (fs::path(jobs[idx].outDir) / "harness.log").string();
      const int block = takeBlock();
      if (block < 0) {
        out.error = "no free UDP port block";
        finish(idx);
        continue;
      }
      out.bus = fmt::format("udp:{}", o.firstPort + 16 * block);
      std::vector<std::string> argv{exe};
      for (auto& a : runArguments(jobs[idx], o, out.bus)) argv.push_back(std::move(a));
      auto child = ChildProcess::spawn("adcs-bench run", argv, out.logPath);
      if (!child) {
        heldBlocks.erase(block);
        out.error = child.error();
        finish(idx);
        continue;
      }
      out.started = true;
      running.push_back(Running{idx, block, std::move(*child), monotonic_s()});
    }
    for (std::size_t r = 0; r < running.size();) {
      if (auto st = running[r].child.poll()) {
        const std::size_t idx = running[r].index;
        result.outcomes[idx].status = *st;
        result.outcomes[idx].wall_s = monotonic_s() - running[r].start;
        heldBlocks.erase(running[r].block);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(r));
        finish(idx);
      } else {
        ++r;
      }
    }
    const double now = monotonic_s();
    if (o.progress && now - lastDraw > 0.25) {
      lastDraw = now;
      drawBar(o.label, done, jobs.size(), failed, running.size(), now - t0);
    }
    if (done < jobs.size()) std::this_thread::sleep_for(10ms);
  }
  if (result.interrupted) {
    // SIGTERM lets each harness flush its run directory and write metrics.json (exit 130).
    for (auto& r : running) {
      result.outcomes[r.index].status = r.child.stop(10000ms);
      result.outcomes[r.index].wall_s = monotonic_s() - r.start;
      finish(r.index);
    }
    running.clear();
  }
  if (o.progress) {
    drawBar(o.label, done, jobs.size(), failed, 0, monotonic_s() - t0);
    std::fprintf(stderr, "\n");
  }
  return result;
}

}  // namespace adcs::bench::campaign
