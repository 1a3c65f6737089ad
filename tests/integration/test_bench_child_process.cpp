// Child process handling of the run harness: exit status, signals, log tail.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "adcs/bench/child_process.hpp"

using namespace adcs::bench;
using namespace std::chrono_literals;

namespace {
std::string tmpLog(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("adcs_bench_") + name + ".log")).string();
}
}  // namespace

TEST(BenchChildProcess, ReportsExitStatusAndLastLogLines) {
  auto c = ChildProcess::spawn("sh", {"/bin/sh", "-c", "echo one; echo two; echo three >&2; exit 3"},
                               tmpLog("exit"));
  ASSERT_TRUE(c.has_value()) << c.error();
  const auto st = c->waitFor(5s);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->exited);
  EXPECT_EQ(st->code, 3);
  EXPECT_EQ(st->describe(), "exit status 3");
  const auto lines = c->lastLogLines(2);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "two");
  EXPECT_EQ(lines[1], "three");
}

TEST(BenchChildProcess, StopSendsSigtermToTheGroupThenSigkill) {
  // A child that ignores SIGTERM is killed after the grace period.
  auto c = ChildProcess::spawn("stubborn", {"/bin/sh", "-c", "trap '' TERM; while :; do sleep 0.05; done"},
                               tmpLog("stubborn"));
  ASSERT_TRUE(c.has_value());
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(c->running());
  const auto st = c->stop(300ms);
  EXPECT_FALSE(st.exited);
  EXPECT_EQ(st.signal, SIGKILL);
}

TEST(BenchChildProcess, MissingExecutableFailsWithStatus127) {
  auto c = ChildProcess::spawn("nothere", {"/nonexistent/adcs-nothing"}, tmpLog("missing"));
  ASSERT_TRUE(c.has_value());
  const auto st = c->waitFor(5s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 127);
}
