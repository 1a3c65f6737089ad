#include "adcs/protocol/transport/mem_bus.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

#include "internal.hpp"

namespace adcs::protocol::transport {

namespace {
struct Pending {
  ReceivedFrame rf;
  std::int64_t due_ns = 0;  // CLOCK_MONOTONIC time from which the frame is visible (delay fault)
};
}  // namespace

class MemBusNode;

struct MemBusHub::Impl {
  std::size_t capacity;
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<MemBusNode*> nodes;
  MemFaults faults;
  std::mt19937_64 rng{1};
  std::function<std::int64_t()> clock = detail::realtimeNs;
  std::string name = "bus";

  bool roll(double p) {
    if (p <= 0.0) return false;
    if (p >= 1.0) return true;
    return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p;
  }
};

class MemBusNode final : public Bus {
 public:
  MemBusNode(std::shared_ptr<MemBusHub> hub, std::string name, BusOptions options)
      : hub_(std::move(hub)), name_(std::move(name)), options_(std::move(options)),
        eventFd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
    std::lock_guard lock(hub_->impl_->mutex);
    hub_->impl_->nodes.push_back(this);
  }
  ~MemBusNode() override {
    {
      std::lock_guard lock(hub_->impl_->mutex);
      auto& nodes = hub_->impl_->nodes;
      nodes.erase(std::remove(nodes.begin(), nodes.end(), this), nodes.end());
    }
    if (eventFd_ >= 0) ::close(eventFd_);
  }

  tl::expected<void, BusError> send(const CanFrame& frame) override {
    if (frame.dlc > 15 || (!frame.extended && !frame.error && frame.id > CanFrame::kMaxStandardId) ||
        frame.id > CanFrame::kMaxExtendedId) {
      std::lock_guard lock(hub_->impl_->mutex);
      ++counters_.errors;
      return tl::unexpected(BusError{BusErrc::BadFrame, uri() + ": frame id or DLC out of range"});
    }
    auto& impl = *hub_->impl_;
    std::lock_guard lock(impl.mutex);
    ++counters_.sent;
    const std::int64_t now_ns = detail::monotonicNs();
    const std::int64_t stamp_ns = impl.clock();
    for (MemBusNode* to : impl.nodes) {
      if (to == this) continue;
      const bool faulty = !impl.faults.applies || impl.faults.applies(name_, to->name_, frame);
      Pending p{ReceivedFrame{frame, stamp_ns}, now_ns};
      if (faulty) {
        if (impl.roll(impl.faults.dropProbability)) continue;
        if (impl.roll(impl.faults.corruptProbability)) corrupt(p.rf.frame, impl.rng);
        p.due_ns = now_ns + impl.faults.delay.count();
        p.rf.timestamp_ns = stamp_ns + impl.faults.delay.count();
      }
      if (faulty && !to->held_ && impl.roll(impl.faults.reorderProbability)) {
        to->held_ = p;  // delivered right after the next frame to this node
        continue;
      }
      to->deliver(p);
      if (faulty && impl.roll(impl.faults.duplicateProbability)) to->deliver(p);
      if (to->held_) {
        Pending late = *to->held_;
        to->held_.reset();
        late.due_ns = std::max(late.due_ns, p.due_ns);
        to->deliver(late);
      }
    }
    impl.changed.notify_all();
    return {};
  }

  tl::expected<std::optional<ReceivedFrame>, BusError> receive(std::chrono::nanoseconds timeout) override {
    auto& impl = *hub_->impl_;
    const std::int64_t deadline = detail::deadlineAfter(timeout.count());
    std::unique_lock lock(impl.mutex);
    for (;;) {
      const std::int64_t now = detail::monotonicNs();
      if (!queue_.empty() && queue_.front().due_ns <= now) {
        ReceivedFrame rf = queue_.front().rf;
        queue_.pop_front();
        if (queue_.empty()) drainEvent();
        if (rf.frame.error) {
          ++counters_.errorFrames;
          ++counters_.errors;
          if (!options_.deliverErrorFrames) continue;
        }
        ++counters_.received;
        return std::optional<ReceivedFrame>{rf};
      }
      if (now >= deadline) return std::optional<ReceivedFrame>{};
      std::int64_t wakeAt = deadline;
      if (!queue_.empty()) wakeAt = std::min(wakeAt, queue_.front().due_ns);
      impl.changed.wait_for(lock, std::chrono::nanoseconds(wakeAt - now));
    }
  }

  tl::expected<void, BusError> setFilters(std::span<const CanFilter> filters, std::uint32_t errorMask) override {
    std::lock_guard lock(hub_->impl_->mutex);
    filters_.assign(filters.begin(), filters.end());
    errorMask_ = errorMask;
    return {};
  }
  BusCounters counters() const override {
    std::lock_guard lock(hub_->impl_->mutex);
    return counters_;
  }
  int pollFd() const override { return eventFd_; }
  std::string uri() const override { return "mem:" + hub_->impl_->name + "/" + name_; }

 private:
  // Called with the hub mutex held.
  void deliver(const Pending& p) {
    if (!passes(p.rf.frame, filters_, errorMask_)) return;
    if (queue_.size() >= hub_->impl_->capacity) {
      ++counters_.dropped;  // like SO_RXQ_OVFL: the receiver was too slow
      return;
    }
    queue_.push_back(p);
    if (queue_.size() == 1) {  // the fd is readable while the queue is not empty
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t n = ::write(eventFd_, &one, sizeof(one));
    }
  }
  void drainEvent() {
    std::uint64_t v = 0;
    [[maybe_unused]] const ssize_t n = ::read(eventFd_, &v, sizeof(v));
  }
  static void corrupt(CanFrame& f, std::mt19937_64& rng) {
    const unsigned bytes = std::min<unsigned>(f.dlc, 8);
    if (bytes > 0 && !f.rtr) {
      const auto bit = static_cast<unsigned>(rng() % (bytes * 8u));
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    } else {
      const auto bit = static_cast<unsigned>(rng() % (f.extended ? 29u : 11u));
      f.id ^= (1u << bit);
    }
  }

  std::shared_ptr<MemBusHub> hub_;
  std::string name_;
  BusOptions options_;
  std::vector<CanFilter> filters_{CanFilter::all()};
  std::uint32_t errorMask_ = kAllErrorClasses;
  BusCounters counters_;
  std::deque<Pending> queue_;
  std::optional<Pending> held_;
  int eventFd_ = -1;
  friend class MemBusHub;
};

MemBusHub::MemBusHub(std::size_t queueCapacity) : impl_(std::make_unique<Impl>()) {
  impl_->capacity = std::max<std::size_t>(queueCapacity, 1);
}
MemBusHub::~MemBusHub() = default;

std::shared_ptr<MemBusHub> MemBusHub::create(std::size_t queueCapacity) {
  return std::make_shared<MemBusHub>(queueCapacity);
}

std::shared_ptr<MemBusHub> MemBusHub::named(const std::string& name) {
  static std::mutex registryMutex;
  static std::map<std::string, std::shared_ptr<MemBusHub>> registry;
  std::lock_guard lock(registryMutex);
  auto& hub = registry[name];
  if (!hub) {
    hub = create();
    hub->impl_->name = name.empty() ? "default" : name;
  }
  return hub;
}

std::unique_ptr<Bus> MemBusHub::attach(std::string name, BusOptions options) {
  return std::make_unique<MemBusNode>(shared_from_this(), std::move(name), std::move(options));
}

void MemBusHub::setFaults(MemFaults faults) {
  std::lock_guard lock(impl_->mutex);
  impl_->rng.seed(faults.seed);
  impl_->faults = std::move(faults);
}

void MemBusHub::setClock(std::function<std::int64_t()> realtimeNs) {
  std::lock_guard lock(impl_->mutex);
  impl_->clock = realtimeNs ? std::move(realtimeNs) : std::function<std::int64_t()>(detail::realtimeNs);
}

}  // namespace adcs::protocol::transport
