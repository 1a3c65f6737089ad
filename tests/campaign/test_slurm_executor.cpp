// The Slurm executor's pieces that need no cluster (issue 16): squeue parsing, the sbatch command line,
// the task's exit file, the campaign options file, and the job script itself, run by bash with a fake
// adcs-bench as Slurm would run task K (the whole path through a real cluster: slurm_campaign.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "adcs/bench/campaign/campaign_state.hpp"
#include "adcs/bench/campaign/slurm_executor.hpp"

namespace c = adcs::bench::campaign;
namespace fs = std::filesystem;

namespace {
fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("adcs-slurm-unit-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(SlurmExecutor, ParsesExpandedAndRangedSqueueLines) {
  const auto s = c::parseSqueueStates("0|COMPLETED\n1|RUNNING\n[2-4%2]|PENDING\n7,9|PENDING\nnoise\n|RUNNING\n5|\n6|TIMEOUT \n");
  ASSERT_EQ(s.size(), 8U);
  EXPECT_EQ(s.at(0), "COMPLETED");
  EXPECT_EQ(s.at(1), "RUNNING");
  EXPECT_EQ(s.at(2), "PENDING");
  EXPECT_EQ(s.at(4), "PENDING");
  EXPECT_EQ(s.at(6), "TIMEOUT");
  EXPECT_EQ(s.at(7), "PENDING");
  EXPECT_EQ(s.at(9), "PENDING");
  EXPECT_EQ(s.count(5), 0U);
  EXPECT_TRUE(c::parseSqueueStates("slurm_load_jobs error: Invalid job id specified\n").empty());
  EXPECT_TRUE(c::slurmStateFinal("TIMEOUT"));
  EXPECT_TRUE(c::slurmStateFinal("CANCELLED+"));
  EXPECT_FALSE(c::slurmStateFinal("RUNNING"));
  EXPECT_FALSE(c::slurmStateFinal("PENDING"));
}

TEST(SlurmExecutor, SbatchLineCarriesTheArrayAndTheOptions) {
  c::SlurmOptions s;
  s.partition = "short";
  s.account = "adcs";
  s.timeLimit = "0:30:00";
  s.extraArgs = {"--qos=low", "--mem=2G"};
  const auto a = c::sbatchArguments(s, "/shared/c1/slurm", 6, 2, "adcs-runs");
  const auto has = [&](const std::string& x) { return std::find(a.begin(), a.end(), x) != a.end(); };
  EXPECT_TRUE(has("--array=0-5%2"));
  EXPECT_TRUE(has("--time=0:30:00"));
  EXPECT_TRUE(has("--partition=short"));
  EXPECT_TRUE(has("--account=adcs"));
  EXPECT_TRUE(has("--qos=low") && has("--mem=2G"));
  EXPECT_TRUE(has("--output=/shared/c1/slurm/logs/task-%a.log"));
  EXPECT_EQ(a.back(), "/shared/c1/slurm/job.sh");
  s.partition.clear();
  const auto b = c::sbatchArguments(s, "/d", 1, 0, "x");
  EXPECT_NE(std::find(b.begin(), b.end(), "--array=0-0"), b.end());  // no %P: as many at once as Slurm gives
  EXPECT_EQ(std::count_if(b.begin(), b.end(), [](const std::string& x) { return x.rfind("--partition", 0) == 0; }), 0);
}

TEST(SlurmExecutor, ExitFileAndMissingFile) {
  const fs::path d = tempDir("exit");
  std::ofstream(d / "e") << "3 100.5 160.25 48432 node7\n";
  const auto e = c::readTaskExit((d / "e").string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, 3);
  EXPECT_DOUBLE_EQ(e->end_s - e->start_s, 59.75);
  EXPECT_EQ(e->port, "48432");
  EXPECT_EQ(e->host, "node7");
  EXPECT_FALSE(c::readTaskExit((d / "none").string()));
  std::ofstream(d / "bad") << "x\n";
  EXPECT_FALSE(c::readTaskExit((d / "bad").string()));
  fs::remove_all(d);
}

// The job script as Slurm runs task 1: it must pick line 2, run adcs-bench with that line's scenario and
// directory on a port block of its own, record the exit code, and release its port lock.
TEST(SlurmExecutor, JobScriptRunsItsLineOnItsOwnBusAndRecordsTheExit) {
  const fs::path d = tempDir("script");
  const fs::path fake = d / "fake-bench";
  std::ofstream(fake) << "#!/bin/bash\necho \"$@\" > \"$(dirname \"$0\")/args-$SLURM_ARRAY_TASK_ID\"\necho hello\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  std::ofstream(d / "tasks.tsv") << "/s/run-000.toml\t" << (d / "run-000").string() << "\n/s/run-001.toml\t" << (d / "run-001").string() << "\n";
  c::PoolOptions pool;
  pool.firstPort = static_cast<std::uint16_t>(50000 + 16 * (::getpid() % 200));
  pool.blocks = 4;
  pool.fswPath = "/opt/fsw";
  std::ofstream(d / "job.sh") << c::slurmJobScript(d.string(), fake.string(), pool);
  const std::string cmd = "SLURM_ARRAY_TASK_ID=1 bash " + (d / "job.sh").string() + " > " + (d / "out.txt").string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3) << slurp(d / "out.txt");
  const std::string args = slurp(d / "args-1");
  EXPECT_NE(args.find("run /s/run-001.toml --bus udp:"), std::string::npos) << args;
  EXPECT_NE(args.find("--out " + (d / "run-001").string()), std::string::npos) << args;
  EXPECT_NE(args.find("--clock lockstep"), std::string::npos);
  EXPECT_NE(args.find("--fsw /opt/fsw"), std::string::npos);
  EXPECT_EQ(slurp(d / "run-001" / "harness.log"), "hello\n");
  const auto e = c::readTaskExit((d / "run-001" / "slurm-task.exit").string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, 3);
  const int port = std::stoi(e->port);
  EXPECT_GE(port, pool.firstPort);
  EXPECT_LT(port, pool.firstPort + 16 * pool.blocks);
  EXPECT_EQ((port - pool.firstPort) % 16, 0);
  EXPECT_NE(args.find("--bus udp:" + e->port), std::string::npos);
  // The port lock is gone once the task ended.
  const fs::path lock = fs::path("/tmp") / ("adcs-bench-bus-" + std::to_string(::getuid())) / ("block-" + std::to_string((port - pool.firstPort) / 16));
  EXPECT_FALSE(fs::exists(lock));
  // A task index beyond the list fails with a message, without running anything.
  const std::string bad = "SLURM_ARRAY_TASK_ID=5 bash " + (d / "job.sh").string() + " > " + (d / "bad.txt").string() + " 2>&1";
  const int st2 = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(st2), 2);
  EXPECT_NE(slurp(d / "bad.txt").find("no line 6"), std::string::npos);
  fs::remove_all(d);
}

TEST(SlurmExecutor, CampaignOptionsFileRoundTrips) {
  const fs::path d = tempDir("state");
  c::CampaignOptions o;
  o.scenario = "/abs/s.toml";
  o.outDir = "/abs/c";
  o.runs = 7;
  o.masterSeed = 18446744073709551557ULL;  // beyond 2^53: must not pass through a double
  o.runSeeds = {1, 18446744073709551615ULL};
  o.duration_s = 300.5;
  o.require = {"ape_sunlit_deg"};
  o.keep = c::KeepFiles::All;
  o.pool.jobs = 50;
  o.pool.fswPath = "/x/fsw";
  o.executor.kind = c::ExecutorKind::Slurm;
  o.executor.slurm.partition = "p";
  o.executor.slurm.extraArgs = {"--qos=a b"};
  ASSERT_TRUE(c::writeCampaignState((d / "o.json").string(), o));
  const auto r = c::readCampaignState((d / "o.json").string());
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->masterSeed, o.masterSeed);
  EXPECT_EQ(r->runSeeds, o.runSeeds);
  EXPECT_EQ(r->duration_s, 300.5);
  EXPECT_EQ(r->require, o.require);
  EXPECT_EQ(r->keep, c::KeepFiles::All);
  EXPECT_EQ(r->pool.jobs, 50);
  EXPECT_EQ(r->pool.fswPath, "/x/fsw");
  EXPECT_EQ(r->executor.kind, c::ExecutorKind::Slurm);
  EXPECT_EQ(r->executor.slurm.extraArgs, o.executor.slurm.extraArgs);
  std::ofstream(d / "bad.json") << "{\"format\": \"adcs-bench campaign options 1\", \"runs\": \"x\"}";
  EXPECT_FALSE(c::readCampaignState((d / "bad.json").string()));
  std::ofstream(d / "trunc.json") << "{\"format\": ";
  EXPECT_FALSE(c::readCampaignState((d / "trunc.json").string()));
  EXPECT_FALSE(c::readCampaignState((d / "none.json").string()));
  fs::remove_all(d);
}
