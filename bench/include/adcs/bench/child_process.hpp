#pragma once
// A child process of the run harness (issue 6: children never outlive the harness).
//  - The child asks the kernel for SIGKILL when the harness dies (prctl PR_SET_PDEATHSIG), and checks
//    that the harness did not die before that call (race between fork and prctl).
//  - The child leads its own process group, so a terminal ^C reaches only the harness, which then
//    stops the children in order (SIGTERM to the group, SIGKILL after a grace period) with files flushed.
//  - stdout and stderr go to a log file in the run directory; its last lines are kept for the report
//    when the child dies.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>
#include <tl/expected.hpp>

namespace adcs::bench {

struct ExitStatus {
  bool exited = false;  // normal exit (code valid) or killed by a signal (signal valid)
  int code = 0;
  int signal = 0;
  bool success() const { return exited && code == 0; }
  std::string describe() const;
};

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ~ChildProcess();  // stops the child if still running

  static tl::expected<ChildProcess, std::string> spawn(const std::string& name,
                                                       const std::vector<std::string>& argv,
                                                       const std::string& logPath);

  // Non-blocking: the exit status if the child has ended.
  std::optional<ExitStatus> poll();
  // Blocks up to `timeout` for the child to end.
  std::optional<ExitStatus> waitFor(std::chrono::milliseconds timeout);
  // SIGTERM to the child's group, SIGKILL after `grace`; returns the final status.
  ExitStatus stop(std::chrono::milliseconds grace);
  void signal(int sig) const;

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  const std::string& logPath() const { return logPath_; }
  bool running() const { return pid_ > 0 && !status_; }
  std::optional<ExitStatus> status() const { return status_; }
  // The last `n` lines of the child's log.
  std::vector<std::string> lastLogLines(std::size_t n) const;

 private:
  std::string name_;
  std::string logPath_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

}  // namespace adcs::bench
