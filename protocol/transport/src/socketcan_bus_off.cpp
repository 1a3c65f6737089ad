// SocketCanBus: controller bus-off. Linux drivers report bus-off with an error frame of class
// CAN_ERR_BUSOFF (can_bus_off() in drivers/net/can/dev; the carrier goes off, the controller stops
// transmitting) and the restart with one of class CAN_ERR_RESTARTED (can_restart()). A manual restart
// (can_do_restart(), netlink IFLA_CAN_RESTART) is refused by the kernel with EINVAL when restart-ms is
// set (the kernel restarts by itself) and with EBUSY when the controller is not bus-off; it needs
// CAP_NET_ADMIN (EPERM otherwise). Nothing here runs on a thread of its own: restarts that wait for the
// rate limit are made from receive()/send(), which every adcs-hil process calls at least every cycle.
#include <linux/can/error.h>
#include <linux/can/netlink.h>

#include <libsocketcan.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <limits>

#include "adcs/protocol/transport/socketcan_bus.hpp"
#include "internal.hpp"

namespace adcs::protocol::transport {

std::int64_t SocketCanBus::nowNs() const {
  return options_.monotonicClock ? options_.monotonicClock() : detail::monotonicNs();
}

CanControllerProbe SocketCanBus::probeController() const {
  if (options_.controllerProbe) return options_.controllerProbe(interface_);
  CanControllerProbe p;
  // As in linkInfo(): a virtual interface (vcan, vxcan) has no parent device and no IFLA_CAN data.
  std::error_code ec;
  p.controller = std::filesystem::exists("/sys/class/net/" + interface_ + "/device", ec);
  if (!p.controller) return p;
  __u32 restartMs = 0;
  if (can_get_restart_ms(interface_.c_str(), &restartMs) == 0) p.restartMs = restartMs;
  int state = 0;
  p.busOff = can_get_state(interface_.c_str(), &state) == 0 && state == CAN_STATE_BUS_OFF;
  return p;
}

void SocketCanBus::onErrorFrame(const CanFrame& frame) {
  // A restart report first, so that a frame carrying both classes leaves the bus bus-off.
  if ((frame.id & CAN_ERR_RESTARTED) != 0) {
    ++counters_.restarted;
    if (busOff_.active) leaveBusOff("controller restarted (CAN_ERR_RESTARTED)");
  }
  // A controller that recovers by itself reports "back to error-active" (CAN_ERR_CRTL_ACTIVE in data[1]).
  if ((frame.id & CAN_ERR_CRTL) != 0 && (frame.data[1] & CAN_ERR_CRTL_ACTIVE) != 0 && busOff_.active) {
    leaveBusOff("controller back to error-active (CAN_ERR_CRTL_ACTIVE)");
  }
  if ((frame.id & CAN_ERR_BUSOFF) != 0) {
    // Drivers may repeat the report while the controller stays off: one event until it is back.
    if (!busOff_.active) enterBusOff();
  }
}

void SocketCanBus::enterBusOff() {
  ++counters_.busOff;
  const std::string head = uri() + ": bus-off #" + std::to_string(counters_.busOff) + " (CAN_ERR_BUSOFF error frame)";
  const CanControllerProbe probe = probeController();
  busOff_.failures = 0;
  if (!probe.controller) {
    // vcan/vxcan: no controller that could be off or restarted; the frame was written by a peer (fault
    // injection, a test). Counted and reported; sending goes on, as the kernel keeps delivering.
    ++counters_.restartsSkipped;
    options_.log(LogLevel::Warning, head + " on a virtual interface: no controller to restart, not restarted");
    return;
  }
  busOff_.active = true;
  const std::int64_t now = nowNs();
  const std::int64_t interval_ns = std::chrono::nanoseconds(options_.busOffRestartInterval).count();
  if (probe.restartMs > 0 || !options_.restartOnBusOff) {
    ++counters_.restartsSkipped;
    busOff_.ours = false;
    busOff_.status = probe.restartMs > 0
                         ? "the kernel restarts it after restart-ms " + std::to_string(probe.restartMs)
                         : "restart on bus-off disabled; restart it with: ip link set " + interface_ + " type can restart";
    options_.log(probe.restartMs > 0 ? LogLevel::Warning : LogLevel::Error, head + ": not restarted by us, " + busOff_.status);
    // Re-check the controller state now and then, in case the CAN_ERR_RESTARTED frame is masked out.
    busOff_.pending = true;
    busOff_.due_ns = now + interval_ns;
    return;
  }
  busOff_.ours = true;
  const std::int64_t earliest = busOff_.restartedOnce ? busOff_.lastRestart_ns + interval_ns
                                                      : std::numeric_limits<std::int64_t>::min();
  if (now >= earliest) {
    options_.log(LogLevel::Warning, head + ": restarting the controller (can_do_restart)");
    attemptRestart();
    return;
  }
  // Bus-off again within the rate limit: a bus that keeps going off gets one restart per interval.
  ++counters_.restartsDeferred;
  busOff_.pending = true;
  busOff_.due_ns = earliest;
  busOff_.status = "restart pending (at most one per " + std::to_string(options_.busOffRestartInterval.count()) + " ms)";
  options_.log(LogLevel::Warning, head + ": " + busOff_.status);
}

void SocketCanBus::leaveBusOff(const std::string& why) {
  busOff_.active = false;
  busOff_.pending = false;
  busOff_.failures = 0;
  busOff_.status.clear();
  options_.log(LogLevel::Info, uri() + ": bus-off over: " + why);
}

void SocketCanBus::attemptRestart() {
  const std::int64_t now = nowNs();
  ++counters_.restartsRequested;
  busOff_.lastRestart_ns = now;
  busOff_.restartedOnce = true;
  busOff_.pending = false;
  errno = 0;
  const int r = options_.restartSyscall ? options_.restartSyscall(interface_) : can_do_restart(interface_.c_str());
  const int err = errno;
  if (r == 0) {
    // can_restart() is synchronous: the controller is started again when the call returns.
    leaveBusOff("controller restarted by can_do_restart");
    return;
  }
  if (err == EBUSY) {
    // The kernel refuses because the controller is not bus-off (any more): it came back by itself.
    leaveBusOff("controller no longer bus-off (can_do_restart: EBUSY)");
    return;
  }
  ++counters_.restartsFailed;
  ++busOff_.failures;
  const std::string why = err == 0 ? std::string("failed") : detail::errnoText(err);
  if (err == EINVAL) {
    // restart-ms was configured meanwhile: the kernel restarts it; stop trying, keep re-checking.
    busOff_.ours = false;
    busOff_.status = "can_do_restart refused (EINVAL: automatic restart configured), the kernel restarts it";
  } else {
    busOff_.status = "can_do_restart failed: " + why + (err == EPERM || err == EACCES ? " (needs CAP_NET_ADMIN)" : "");
  }
  // Retry (or re-check) at doubling intervals, bounded; only the first failure of an event is logged.
  const std::int64_t base_ns = std::chrono::nanoseconds(options_.busOffRestartInterval).count();
  const std::int64_t max_ns = std::max(base_ns, std::chrono::nanoseconds(options_.busOffRestartIntervalMax).count());
  std::int64_t wait_ns = base_ns;
  for (int i = 1; i < busOff_.failures && wait_ns < max_ns; ++i) wait_ns *= 2;
  wait_ns = std::min(wait_ns, max_ns);
  busOff_.pending = true;
  busOff_.due_ns = now + wait_ns;
  if (busOff_.failures == 1) {
    options_.log(LogLevel::Error, uri() + ": bus-off #" + std::to_string(counters_.busOff) + ": " + busOff_.status +
                                      "; retrying every " + std::to_string(base_ns / 1'000'000) + ".." +
                                      std::to_string(max_ns / 1'000'000) + " ms, send() fails meanwhile");
  }
}

void SocketCanBus::serviceBusOff() {
  if (!busOff_.active || !busOff_.pending || nowNs() < busOff_.due_ns) return;
  if (busOff_.ours) {
    attemptRestart();
    return;
  }
  // Restarted by the kernel (restart-ms) or the operator: ask the controller state.
  if (!probeController().busOff) {
    leaveBusOff("controller state no longer BUS-OFF");
    return;
  }
  busOff_.due_ns = nowNs() + std::chrono::nanoseconds(options_.busOffRestartInterval).count();
}

std::int64_t SocketCanBus::nsUntilBusOffWork() const {
  if (!busOff_.active || !busOff_.pending) return -1;
  return std::max<std::int64_t>(0, busOff_.due_ns - nowNs());
}

}  // namespace adcs::protocol::transport
