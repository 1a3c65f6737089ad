#include "adcs/bench/watch/frame_source.hpp"

#include <fmt/format.h>
#include <thread>
#include <time.h>

#include "adcs/protocol/transport/open_bus.hpp"

namespace adcs::bench::watch {
namespace t = adcs::protocol::transport;
using Clock = std::chrono::steady_clock;

namespace {
std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class LiveSource final : public FrameSource {
 public:
  explicit LiveSource(std::unique_ptr<t::Bus> bus) : bus_(std::move(bus)) {}
  std::optional<t::ReceivedFrame> next(std::chrono::nanoseconds timeout) override {
    auto rx = bus_->receive(timeout);
    if (!rx) {
      ++receiveErrors_;
      lastError_ = rx.error().message;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a failing socket must not spin
      return std::nullopt;
    }
    return *rx;
  }
  std::int64_t now_ns() const override { return realtimeNs(); }
  SourceInfo info() const override {
    SourceInfo i;
    i.uri = bus_->uri();
    i.kind = "live";
    const auto c = bus_->counters();
    i.receiverDrops = c.dropped;
    i.receiveErrors = receiveErrors_;
    return i;
  }

 private:
  std::unique_ptr<t::Bus> bus_;
  std::uint64_t receiveErrors_ = 0;
  std::string lastError_;
};

class ReplaySource final : public FrameSource {
 public:
  ReplaySource(std::string path, double speed) : path_(std::move(path)), in_(path_), reader_(in_), speed_(speed) {}
  bool ok() const { return static_cast<bool>(in_); }
  bool scanSpan() {
    // The recording's time span, for the progress figure: first and last timestamp.
    std::ifstream in(path_);
    t::CandumpLogReader r(in);
    bool any = false;
    while (auto rec = r.next()) {
      if (!*rec) continue;
      if (!any) first_ns_ = (*rec)->timestamp_ns;
      last_ns_ = (*rec)->timestamp_ns;
      any = true;
    }
    return any;
  }
  std::optional<t::ReceivedFrame> next(std::chrono::nanoseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    while (true) {
      if (!pending_ && !ended_) readOne();
      if (!pending_) {
        std::this_thread::sleep_until(deadline);  // the end: nothing more to give
        return std::nullopt;
      }
      const auto due = dueOf(pending_->timestamp_ns);
      if (due <= Clock::now()) {
        auto out = std::move(*pending_);
        pending_.reset();
        position_ns_ = out.timestamp_ns;
        return out;
      }
      if (due > deadline) {
        std::this_thread::sleep_until(deadline);
        return std::nullopt;
      }
      std::this_thread::sleep_until(due);
    }
  }
  std::int64_t now_ns() const override {
    if (ended_ && !pending_) return last_ns_;
    if (!started_) return first_ns_;
    if (speed_ <= 0.0) return position_ns_;
    const double elapsed_ns = static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - wall0_).count());
    return std::min(last_ns_, log0_ns_ + static_cast<std::int64_t>(elapsed_ns * speed_));
  }
  SourceInfo info() const override {
    SourceInfo i;
    i.uri = "replay:" + path_;
    i.kind = "replay";
    i.speed = speed_;
    i.ended = ended_ && !pending_;
    const double span = static_cast<double>(last_ns_ - first_ns_);
    i.replayProgress = span > 0 ? static_cast<double>(position_ns_ - first_ns_) / span : (i.ended ? 1.0 : 0.0);
    return i;
  }
  std::vector<std::string> takeUnreadable() override {
    std::vector<std::string> out;
    out.swap(unreadable_);
    return out;
  }

 private:
  Clock::time_point dueOf(std::int64_t ts_ns) {
    if (!started_) {
      started_ = true;
      wall0_ = Clock::now();
      log0_ns_ = ts_ns;
    }
    if (speed_ <= 0.0) return Clock::now();
    const double offset_ns = static_cast<double>(ts_ns - log0_ns_) / speed_;
    return wall0_ + std::chrono::nanoseconds(static_cast<std::int64_t>(offset_ns));
  }
  void readOne() {
    while (auto rec = reader_.next()) {
      if (!*rec) {
        unreadable_.push_back(fmt::format("{}:{}: {}", path_, rec->error().lineNumber, rec->error().message));
        continue;
      }
      pending_ = t::ReceivedFrame{(*rec)->frame, (*rec)->timestamp_ns};
      return;
    }
    ended_ = true;
  }

  std::string path_;
  std::ifstream in_;
  t::CandumpLogReader reader_;
  double speed_;
  std::optional<t::ReceivedFrame> pending_;
  bool ended_ = false;
  bool started_ = false;
  Clock::time_point wall0_{};
  std::int64_t log0_ns_ = 0, first_ns_ = 0, last_ns_ = 0, position_ns_ = 0;
  std::vector<std::string> unreadable_;
};
}  // namespace

tl::expected<std::unique_ptr<FrameSource>, std::string> openLiveSource(const std::string& uri, int receiveBuffer_B) {
  if (uri.rfind("mem", 0) == 0) return tl::make_unexpected(fmt::format("bus '{}': an in-memory bus lives inside one process", uri));
  t::BusOptions bo;
  bo.log = [](t::LogLevel level, std::string_view line) {
    if (level != t::LogLevel::Info) std::fprintf(stderr, "adcs-bench watch: %.*s\n", static_cast<int>(line.size()), line.data());
  };
  bo.receiveBufferBytes = receiveBuffer_B;
  auto bus = t::openBus(uri, bo);
  if (!bus) return tl::make_unexpected(bus.error().message);
  return std::unique_ptr<FrameSource>(std::make_unique<LiveSource>(std::move(*bus)));
}

tl::expected<std::unique_ptr<FrameSource>, std::string> openReplaySource(const std::string& path, double speed) {
  if (!(speed >= 0.0)) return tl::make_unexpected("--speed must be >= 0 (0: as fast as possible)");
  auto src = std::make_unique<ReplaySource>(path, speed);
  if (!src->ok()) return tl::make_unexpected(fmt::format("cannot read {}", path));
  if (!src->scanSpan()) return tl::make_unexpected(fmt::format("{}: no candump -L frame in the file", path));
  return std::unique_ptr<FrameSource>(std::move(src));
}

}  // namespace adcs::bench::watch
