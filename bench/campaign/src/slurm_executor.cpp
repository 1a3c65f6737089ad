#include "adcs/bench/campaign/slurm_executor.hpp"

#include "adcs/bench/host.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace adcs::bench::campaign {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Captured {
  int status = -1;  // exit code of the command (-1: could not run it)
  std::string output;  // stdout and stderr
};
// Slurm's client programs (sbatch, squeue, scancel): short-lived, their output is what we need.
Captured capture(const std::vector<std::string>& argv) {
  std::string cmd;
  for (const auto& a : argv) {
    if (!cmd.empty()) cmd += ' ';
    cmd += shellQuote(a);
  }
  cmd += " 2>&1";
  Captured c;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return c;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) c.output.append(buf, n);
  const int st = ::pclose(p);
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

std::string lastLine(const std::string& text) {
  std::string line, last;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

std::string taskLogPath(const std::string& batchDir, std::size_t k) {
  return (fs::path(batchDir) / "logs" / fmt::format("task-{}.log", k)).string();
}
}  // namespace

bool slurmStateFinal(const std::string& s) {
  for (const char* f : {"COMPLETED", "FAILED", "TIMEOUT", "CANCELLED", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY", "BOOT_FAIL",
                        "DEADLINE", "SPECIAL_EXIT"}) {
    if (s.rfind(f, 0) == 0) return true;
  }
  return false;
}

std::map<std::size_t, std::string> parseSqueueStates(const std::string& text) {
  std::map<std::size_t, std::string> states;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos || bar == 0) continue;
    std::string ids = line.substr(0, bar);
    std::string state = line.substr(bar + 1);
    while (!state.empty() && (state.back() == ' ' || state.back() == '\r')) state.pop_back();
    if (state.empty()) continue;
    if (const auto pct = ids.find('%'); pct != std::string::npos) ids.resize(pct);
    if (!ids.empty() && ids.front() == '[') ids = ids.substr(1, ids.find(']') == std::string::npos ? std::string::npos : ids.find(']') - 1);
    // "3", "0-5" or "0,2,4-6"
    std::istringstream parts(ids);
    for (std::string part; std::getline(parts, part, ',');) {
      try {
        std::size_t used = 0;
        const unsigned long a = std::stoul(part, &used);
        unsigned long b = a;
        if (used < part.size()) {
          if (part[used] != '-') continue;
          std::size_t used2 = 0;
          b = std::stoul(part.substr(used + 1), &used2);
          if (used + 1 + used2 != part.size() || b < a || b - a > 1000000) continue;
        }
        for (unsigned long k = a; k <= b; ++k) states[k] = state;
      } catch (const std::exception&) {
        continue;
      }
    }
  }
  return states;
}

std::optional<TaskExit> readTaskExit(const std::string& path) {
  std::ifstream in(path);
  TaskExit e;
  if (!(in >> e.code >> e.start_s >> e.end_s)) return std::nullopt;
  in >> e.port >> e.host;
  return e;
}

std::string slurmJobScript(const std::string& batchDir, const std::string& benchExe, const PoolOptions& pool) {
  std::string extra;
  if (!pool.plantdPath.empty()) extra += " --plantd " + shellQuote(pool.plantdPath);
  if (!pool.fswPath.empty()) extra += " --fsw " + shellQuote(pool.fswPath);
  const int blocks = std::max(1, pool.blocks);
  return fmt::format(
      R"SH(#!/bin/bash
# Written by adcs-bench (Slurm executor, bench/campaign/src/slurm_executor.cpp): task K of the array runs
# line K+1 of tasks.tsv ("scenario<TAB>run directory") as one `adcs-bench run` on a UDP bus of its own.
set -u
batch={batch}
k=${{SLURM_ARRAY_TASK_ID:?not a Slurm array task}}
line=$(sed -n "$((k + 1))p" "$batch/tasks.tsv")
[[ -n $line ]] || {{ echo "adcs-bench slurm task $k: no line $((k + 1)) in $batch/tasks.tsv" >&2; exit 2; }}
scenario=${{line%%$'\t'*}}
out=${{line#*$'\t'}}
mkdir -p "$out" || exit 2
rm -f "$out/slurm-task.exit"

# A block of 16 UDP ports no other task on this node holds: mkdir is atomic, the lock lives as long as
# this script (a lock whose owner is dead is reclaimed), and the ports must be unused in /proc/net/udp.
locks=/tmp/adcs-bench-bus-$(id -u)
mkdir -p "$locks"
first={first}; blocks={blocks}
port=""; lock=""
ports_unused() {{
  local p
  for ((p = $1; p < $1 + 16; p++)); do
    grep -qi "^ *[0-9]*: [0-9A-F]*:$(printf '%04X' "$p") " /proc/net/udp 2>/dev/null && return 1
  done
  return 0
}}
for ((n = 0; n < 2 * blocks; n++)); do
  [[ -z $port ]] || break
  b=$(( (k + n) % blocks )); d="$locks/block-$b"
  if mkdir "$d" 2>/dev/null; then
    echo $$ >"$d/pid"
    if ports_unused $((first + 16 * b)); then port=$((first + 16 * b)); lock=$d; else rm -rf "$d"; fi
  elif [[ -f $d/pid ]] && ! kill -0 "$(cat "$d/pid" 2>/dev/null)" 2>/dev/null; then
    rm -rf "$d"
  fi
done
[[ -n $port ]] || {{ echo "adcs-bench slurm task $k: no free UDP port block on $(hostname)" >&2; exit 3; }}
trap 'rm -rf "$lock"' EXIT
trap 'exit 143' TERM INT

start=$(date +%s.%N)
{exe} run "$scenario" --bus "udp:$port" --clock {clock} --out "$out" --quiet{extra} >"$out/harness.log" 2>&1
code=$?
echo "$code $start $(date +%s.%N) $port $(hostname)" >"$out/slurm-task.exit.part" && mv "$out/slurm-task.exit.part" "$out/slurm-task.exit"
exit $code
)SH",
      fmt::arg("batch", shellQuote(batchDir)), fmt::arg("first", pool.firstPort), fmt::arg("blocks", blocks),
      fmt::arg("exe", shellQuote(benchExe)), fmt::arg("clock", shellQuote(pool.clock)), fmt::arg("extra", extra));
}

std::vector<std::string> sbatchArguments(const SlurmOptions& s, const std::string& batchDir, std::size_t tasks, int parallel,
                                         const std::string& jobName) {
  std::vector<std::string> a{"--parsable",
                             fmt::format("--array=0-{}{}", tasks == 0 ? 0 : tasks - 1, parallel > 0 ? fmt::format("%{}", parallel) : ""),
                             "--job-name=" + jobName,
                             "--output=" + (fs::path(batchDir) / "logs" / "task-%a.log").string(),
                             "--chdir=" + batchDir,
                             "--ntasks=1",
                             fmt::format("--cpus-per-task={}", std::max(1, s.cpusPerTask)),
                             "--time=" + s.timeLimit};
  if (!s.partition.empty()) a.push_back("--partition=" + s.partition);
  if (!s.account.empty()) a.push_back("--account=" + s.account);
  for (const auto& x : s.extraArgs) a.push_back(x);
  a.push_back((fs::path(batchDir) / "job.sh").string());
  return a;
}

tl::expected<SlurmBatch, std::string> submitSlurmArray(const std::vector<RunJob>& jobs, const PoolOptions& pool,
                                                       const SlurmOptions& slurm, const std::string& batchDirIn) {
  const std::string batchDir = fs::absolute(batchDirIn).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(fs::path(batchDir) / "logs", ec);
  if (ec) return tl::unexpected(fmt::format("cannot create {}: {}", batchDir, ec.message()));
  {
    std::ofstream tasks(fs::path(batchDir) / "tasks.tsv");
    for (const auto& j : jobs) {
      if (j.scenario.find_first_of("\t\n") != std::string::npos || j.outDir.find_first_of("\t\n") != std::string::npos) {
        return tl::unexpected("a path holds a tab or a newline: " + j.scenario);
      }
      tasks << fs::absolute(j.scenario).string() << '\t' << fs::absolute(j.outDir).string() << '\n';
      fs::remove(fs::path(j.outDir) / "slurm-task.exit", ec);
    }
    if (!tasks) return tl::unexpected("cannot write " + batchDir + "/tasks.tsv");
  }
  // The tasks run on other nodes: the real path of the executable, never /proc/self/exe.
  const std::string exe = !pool.benchExe.empty() ? fs::absolute(pool.benchExe).string() : selfExecutable("adcs-bench");
  const fs::path script = fs::path(batchDir) / "job.sh";
  {
    std::ofstream out(script);
    out << slurmJobScript(batchDir, exe, pool);
    if (!out) return tl::unexpected("cannot write " + script.string());
  }
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec, ec);
  std::vector<std::string> argv{"sbatch"};
  for (auto& a : sbatchArguments(slurm, batchDir, jobs.size(), pool.jobs, "adcs-" + pool.label)) argv.push_back(std::move(a));
  const Captured c = capture(argv);
  if (c.status != 0) {
    return tl::unexpected(fmt::format("sbatch failed ({}): {}", c.status < 0 ? std::string("could not run it") : fmt::format("exit {}", c.status),
                                      lastLine(c.output)));
  }
  std::string id = lastLine(c.output);
  if (const auto semi = id.find(';'); semi != std::string::npos) id.resize(semi);
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    return tl::unexpected("sbatch printed no job id: " + c.output);
  }
  std::ofstream(fs::path(batchDir) / "job-id") << id << "\n";
  return SlurmBatch{id, batchDir, jobs.size()};
}

tl::expected<SlurmBatch, std::string> readSlurmBatch(const std::string& batchDir) {
  SlurmBatch b;
  b.dir = fs::absolute(batchDir).lexically_normal().string();
  std::ifstream id(fs::path(b.dir) / "job-id");
  if (!(id >> b.jobId)) return tl::unexpected(fmt::format("{}: no job-id (was the batch submitted?)", b.dir));
  std::ifstream tasks(fs::path(b.dir) / "tasks.tsv");
  for (std::string line; std::getline(tasks, line);) ++b.tasks;
  return b;
}

PoolResult waitSlurmArray(const SlurmBatch& batch, const std::vector<RunJob>& jobs, const PoolOptions& pool,
                          const SlurmOptions& slurm, const std::function<void(std::size_t, const JobOutcome&)>& onDone) {
  PoolResult result;
  result.outcomes.resize(jobs.size());
  const InterruptCatcher interrupts;

  std::vector<bool> ended(jobs.size(), false);
  std::vector<double> finalSince(jobs.size(), -1.0);  // first seen ended by Slurm without an exit file
  constexpr double kExitFileGrace_s = 30.0;           // a shared filesystem may show the file late
  std::size_t done = 0, failed = 0;
  const double t0 = monotonic_s();
  std::string lastLineDrawn;
  const bool tty = pool.progress && ::isatty(STDERR_FILENO) == 1;
  const auto finish = [&](std::size_t k) {
    ended[k] = true;
    ++done;
    if (!result.outcomes[k].ok()) ++failed;
    if (onDone) onDone(k, result.outcomes[k]);
  };
  bool cancelled = false;
  double cancelAt = 0.0;
  while (done < jobs.size()) {
    if (interrupts.caught() && !cancelled) {
      capture({"scancel", batch.jobId});
      cancelled = true;
      cancelAt = monotonic_s();
      result.interrupted = true;
      std::fprintf(stderr, "\nadcs-bench: interrupted: cancelled Slurm job %s; collecting the tasks that ended\n", batch.jobId.c_str());
    }
    const Captured q = capture({"squeue", "-r", "-h", "--states=all", "-j", batch.jobId, "-o", "%K|%T"});
    const auto states = q.status == 0 ? parseSqueueStates(q.output) : std::map<std::size_t, std::string>{};
    const double now = monotonic_s();
    std::size_t pending = 0, running = 0;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (ended[k]) continue;
      JobOutcome& out = result.outcomes[k];
      out.logPath = (fs::path(jobs[k].outDir) / "harness.log").string();
      const auto st = states.find(k);
      const std::string state = st == states.end() ? std::string() : st->second;
      if (const auto ex = readTaskExit((fs::path(jobs[k].outDir) / "slurm-task.exit").string())) {
        out.started = true;
        out.status.exited = true;
        out.status.code = ex->code;
        out.wall_s = ex->end_s - ex->start_s;
        out.bus = fmt::format("udp:{}@{}", ex->port, ex->host);
        if (!state.empty() && slurmStateFinal(state) && state != "COMPLETED" && state != "FAILED") {
          out.note = fmt::format("Slurm job {}_{} {}; Slurm log {}", batch.jobId, k, state, taskLogPath(batch.dir, k));
        } else if (ex->code != 0) {
          out.note = fmt::format("Slurm job {}_{}; Slurm log {}", batch.jobId, k, taskLogPath(batch.dir, k));
        }
        finish(k);
        continue;
      }
      // Ended by Slurm (or unknown to squeue: purged, or the query failed) without an exit file yet.
      const bool gone = q.status == 0 && st == states.end();
      if ((!state.empty() && slurmStateFinal(state)) || gone || cancelled) {
        if (finalSince[k] < 0.0) finalSince[k] = now;
        const double grace = cancelled ? 15.0 : (state == "COMPLETED" || state == "FAILED" ? kExitFileGrace_s : 3.0 * slurm.poll_s);
        if (now - finalSince[k] >= grace && (!cancelled || now - cancelAt >= 15.0)) {
          out.started = !state.empty() && state != "PENDING" && state != "CANCELLED";
          out.status.exited = true;
          out.status.code = 1;
          out.error = fmt::format("Slurm job {}_{} {} without an exit file (log {})", batch.jobId, k,
                                  state.empty() ? std::string("not known to squeue") : state, taskLogPath(batch.dir, k));
          out.note = fmt::format("Slurm job {}_{} {}; Slurm log {}", batch.jobId, k, state.empty() ? std::string("lost") : state,
                                 taskLogPath(batch.dir, k));
          finish(k);
          continue;
        }
      }
      if (state == "RUNNING" || state == "COMPLETING" || state == "CONFIGURING" || slurmStateFinal(state)) {
        ++running;
      } else {
        ++pending;
      }
    }
    if (pool.progress) {
      const std::string line = fmt::format("  Slurm job {}: {} pending, {} running, {} done, {} failed of {} {}, elapsed {}", batch.jobId,
                                           pending, running, done - failed, failed, jobs.size(), pool.label, formatDuration(now - t0));
      // On a terminal the line is redrawn; in a log a new line only when the counts change.
      const std::string counts = line.substr(0, line.find(", elapsed"));
      if (tty) {
        std::fprintf(stderr, "\r%s   ", line.c_str());
      } else if (counts != lastLineDrawn) {
        std::fprintf(stderr, "%s\n", line.c_str());
      }
      lastLineDrawn = counts;
      std::fflush(stderr);
    }
    if (done >= jobs.size()) break;
    for (double s = 0.0; s < slurm.poll_s && !interrupts.caught(); s += 0.1) std::this_thread::sleep_for(100ms);
  }
  if (tty) std::fprintf(stderr, "\n");
  return result;
}

}  // namespace adcs::bench::campaign
