#include "adcs/bench/watch/command_sender.hpp"

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <time.h>

#include "adcs/protocol/transport/open_bus.hpp"

namespace adcs::bench::watch {
namespace t = adcs::protocol::transport;
using nlohmann::json;

namespace {
constexpr std::size_t kMaxQueued = 8;  // a page cannot pile up commands behind a silent ADCS

std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

tl::expected<std::unique_ptr<CommandSender>, std::string> CommandSender::open(const std::string& busUri, double timeout_s) {
  t::BusOptions bo;
  bo.log = [](t::LogLevel level, std::string_view line) {
    if (level != t::LogLevel::Info) std::fprintf(stderr, "adcs-bench watch: commands: %.*s\n", static_cast<int>(line.size()), line.data());
  };
  auto bus = t::openBus(busUri, bo);
  if (!bus) return tl::make_unexpected(bus.error().message);
  return std::unique_ptr<CommandSender>(new CommandSender(std::make_unique<ObcClient>(std::move(*bus), timeout_s)));
}

CommandSender::CommandSender(std::unique_ptr<ObcClient> client) : client_(std::move(client)), worker_([this] { work(); }) {}

CommandSender::~CommandSender() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void CommandSender::submit(const json& request, std::function<void(int, json)> done) {
  const std::string command = request.value("command", std::string());
  const std::string value = request.value("value", std::string());
  if (command != "mode" && command != "nmt") {
    done(400, json{{"ok", false}, {"error", "command must be \"mode\" or \"nmt\""}});
    return;
  }
  std::lock_guard lock(mutex_);
  if (jobs_.size() >= kMaxQueued) {
    done(503, json{{"ok", false}, {"error", "too many commands waiting"}});
    return;
  }
  jobs_.push_back(Job{command, value, std::move(done)});
  cv_.notify_one();
}

std::vector<SentCommand> CommandSender::sent() const {
  std::lock_guard lock(mutex_);
  return sent_;
}

void CommandSender::work() {
  while (true) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) {
        for (auto& j : jobs_) j.done(503, json{{"ok", false}, {"error", "watch is stopping"}});
        return;
      }
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    SentCommand s;
    s.t_ns = realtimeNs();
    s.command = job.command + " " + job.value;
    std::fprintf(stderr, "adcs-bench watch: command from the page: %s on %s\n", s.command.c_str(), client_->bus().uri().c_str());
    const auto r = job.command == "mode" ? client_->requestMode(job.value) : client_->nmt(job.value);
    s.ok = r.has_value();
    s.result = s.ok ? (job.command == "mode" ? "accepted by the ADCS" : "sent") : r.error().text;
    std::fprintf(stderr, "adcs-bench watch: command %s: %s\n", s.command.c_str(), s.result.c_str());
    {
      std::lock_guard lock(mutex_);
      sent_.push_back(s);
      if (sent_.size() > 100) sent_.erase(sent_.begin());
    }
    const int status = s.ok ? 200 : (r.error().code == 2 ? 400 : 502);
    job.done(status, json{{"ok", s.ok}, {"command", s.command}, {"result", s.result}});
  }
}

}  // namespace adcs::bench::watch
