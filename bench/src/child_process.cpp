#include "adcs/bench/child_process.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace adcs::bench {
namespace {
ExitStatus fromWaitStatus(int ws) {
  ExitStatus s;
  if (WIFEXITED(ws)) {
    s.exited = true;
    s.code = WEXITSTATUS(ws);
  } else if (WIFSIGNALED(ws)) {
    s.signal = WTERMSIG(ws);
  }
  return s;
}
}  // namespace

std::string ExitStatus::describe() const {
  if (exited) return fmt::format("exit status {}", code);
  return fmt::format("killed by signal {} ({})", signal, strsignal(signal));
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : name_(std::move(other.name_)),
      logPath_(std::move(other.logPath_)),
      pid_(other.pid_),
      status_(other.status_) {
  other.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (running()) stop(std::chrono::milliseconds(2000));
    name_ = std::move(other.name_);
    logPath_ = std::move(other.logPath_);
    pid_ = other.pid_;
    status_ = other.status_;
    other.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (running()) stop(std::chrono::milliseconds(2000));
}

tl::expected<ChildProcess, std::string> ChildProcess::spawn(const std::string& name,
                                                            const std::vector<std::string>& argv,
                                                            const std::string& logPath) {
  if (argv.empty()) return tl::make_unexpected(fmt::format("{}: empty command", name));
  const int logFd = ::open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (logFd < 0) return tl::make_unexpected(fmt::format("cannot write {}: {}", logPath, std::strerror(errno)));
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));  // execv's signature
  args.push_back(nullptr);
  const pid_t parent = getpid();
  // Block SIGINT/SIGTERM around fork so the child starts with default dispositions cleanly.
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(logFd);
    return tl::make_unexpected(fmt::format("{}: fork failed: {}", name, std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the harness died before prctl took effect
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    dup2(logFd, STDOUT_FILENO);
    dup2(logFd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execv(args[0], args.data());
    const char msg[] = "exec failed\n";
    [[maybe_unused]] const auto n = write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so the group exists before we may signal it
  ::close(logFd);
  ChildProcess c;
  c.name_ = name;
  c.logPath_ = logPath;
  c.pid_ = pid;
  return c;
}

std::optional<ExitStatus> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int ws = 0;
  const pid_t r = waitpid(pid_, &ws, WNOHANG);
  if (r == pid_) status_ = fromWaitStatus(ws);
  return status_;
}

std::optional<ExitStatus> ChildProcess::waitFor(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0 && !status_) {
    ::kill(-pid_, sig);
  }
}

ExitStatus ChildProcess::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return {};
  if (poll()) return *status_;
  signal(SIGTERM);
  if (waitFor(grace)) return *status_;
  signal(SIGKILL);
  int ws = 0;
  if (waitpid(pid_, &ws, 0) == pid_) status_ = fromWaitStatus(ws);
  return status_.value_or(ExitStatus{});
}

std::vector<std::string> ChildProcess::lastLogLines(std::size_t n) const {
  std::ifstream in(logPath_);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  return {lines.begin(), lines.end()};
}

}  // namespace adcs::bench
