#include "adcs/bench/watch/watch_run.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <thread>

#include "adcs/bench/watch/bus_state.hpp"
#include "adcs/bench/watch/command_sender.hpp"
#include "adcs/bench/watch/frame_source.hpp"
#include "adcs/bench/watch/shared_history.hpp"
#include "adcs/bench/watch/state_json.hpp"
#include "adcs/bench/watch/telemetry.hpp"
#include "adcs/bench/watch/truth_follower.hpp"
#include "adcs/bench/watch/web_server.hpp"

namespace adcs::bench::watch {
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {
std::atomic<int> gStop{0};
void onSignal(int sig) { gStop.store(sig); }

// One publish: the state once, wrapped with the chart rows kept since the previous publish.
struct Delta {
  std::uint64_t after = 0;  // last seq of the previous publish
  json rows = json::array();
};
}  // namespace

bool parseHttpAddress(const std::string& text, std::string& host, std::uint16_t& port) {
  std::string h = "127.0.0.1", p = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    h = text.substr(0, colon);
    p = text.substr(colon + 1);
    if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  }
  if (h.empty() || p.empty() || p.find_first_not_of("0123456789") != std::string::npos || p.size() > 5) return false;
  const unsigned long v = std::stoul(p);
  if (v > 65535) return false;
  host = h;
  port = static_cast<std::uint16_t>(v);
  return true;
}

bool isLoopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

int runWatch(const WatchOptions& o) {
  const auto fail = [](const std::string& why, int code) {
    std::fprintf(stderr, "adcs-bench watch: %s\n", why.c_str());
    return code;
  };
  if (o.bus.empty() == o.replay.empty()) return fail("give either --bus URI (live) or --replay FILE", 2);
  std::string host;
  std::uint16_t port = 0;
  if (!parseHttpAddress(o.http, host, port)) return fail(fmt::format("bad --http '{}': expected HOST:PORT or PORT", o.http), 2);
  if (o.frame != "jnanam" && o.frame != "pegasus") return fail("--frame must be jnanam or pegasus", 2);
  if (!(o.bitrate_bps > 0) || !(o.publish_Hz > 0 && o.publish_Hz <= 50) || o.history < 16) {
    return fail("--bitrate must be > 0, --rate in (0, 50] Hz, --history >= 16", 2);
  }
  if (!isLoopback(host)) {
    std::fprintf(stderr,
                 "adcs-bench watch: WARNING: serving on %s, not loopback: anyone who can reach this host and port sees "
                 "the bus%s. No authentication, no TLS.\n",
                 host.c_str(), o.allowCommands ? " AND CAN SEND OBC COMMANDS (--allow-commands)" : "");
  }

  auto source = o.replay.empty() ? openLiveSource(o.bus, o.receiveBuffer_B) : openReplaySource(o.replay, o.speed);
  if (!source) return fail(source.error(), o.replay.empty() ? 1 : 2);

  std::unique_ptr<CommandSender> commands;
  if (o.allowCommands) {
    if (o.bus.empty()) return fail("--allow-commands needs a live --bus (a replay has no one to command)", 2);
    auto c = CommandSender::open(o.bus, o.commandTimeout_s);
    if (!c) return fail(fmt::format("commands: {}", c.error()), 1);
    commands = std::move(*c);
  }

  BusState state(WatchConfig{o.bitrate_bps, o.heartbeatTimeout_s});
  SharedHistory history(Telemetry::rowColumns(), TruthFollower::rowColumns(), o.history);
  std::unique_ptr<TruthFollower> truth;
  if (!o.truth.empty()) {
    truth = std::make_unique<TruthFollower>(o.truth, o.frame == "pegasus" ? OrbitFrame::Pegasus : OrbitFrame::Jnanam,
                                            [&state](double t_s) { return state.estimateAt(t_s); });
  }

  boost::asio::io_context io;
  auto work = boost::asio::make_work_guard(io);
  WebServer server(io, ServerOptions{host, port, o.webDir, o.libDir}, history, commands.get());
  if (auto r = server.start(); !r) return fail(r.error(), 1);
  std::thread serverThread([&io] { io.run(); });

  const std::string shownHost = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  const std::string url = fmt::format("http://{}:{}/", shownHost, server.port());
  const SourceInfo first = (*source)->info();
  if (!o.quiet) {
    std::fprintf(stderr, "adcs-bench watch: %s on %s, %s; open %s\n",
                 first.kind == "live" ? "listening (receive only)" : "replaying", first.uri.c_str(),
                 o.allowCommands ? "OBC commands ALLOWED from the page" : "read-only", url.c_str());
  }
  if (!o.readyFile.empty()) {
    std::ofstream(o.readyFile) << url << "\n";
  }

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  gStop.store(0);

  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o.publish_Hz));
  auto nextPublish = Clock::now() + period;
  Delta telemetryDelta, truthDelta;
  bool endedShown = false;
  const auto buildUpdate = [&](bool final) {
    for (auto& line : (*source)->takeUnreadable()) state.onUnreadable(std::move(line), (*source)->now_ns());
    if (truth) {
      for (const auto& row : truth->poll()) {
        const auto values = TruthFollower::toRow(row);
        if (const auto seq = history.offer(Series::Truth, values)) truthDelta.rows.push_back(rowJson(seq, values));
      }
    }
    SourceInfo info = (*source)->info();
    info.ended = info.ended || final;
    ClientInfo ci{server.clients(), server.served(), server.dropped(), commands != nullptr};
    json st = stateJson(state, truth.get(), info, ci, (*source)->now_ns());
    if (commands) {
      json sent = json::array();
      for (const auto& c : commands->sent()) sent.push_back({{"t_ns", c.t_ns}, {"command", c.command}, {"ok", c.ok}, {"result", c.result}});
      st["commands"]["sent_from_page"] = std::move(sent);
    }
    auto stateText = std::make_shared<const std::string>(st.dump());
    json rows = {{"telemetry", {{"after", telemetryDelta.after}, {"data", std::move(telemetryDelta.rows)}}},
                 {"truth", {{"after", truthDelta.after}, {"data", std::move(truthDelta.rows)}}}};
    telemetryDelta = Delta{history.lastSeq(Series::Telemetry), json::array()};
    truthDelta = Delta{history.lastSeq(Series::Truth), json::array()};
    auto update = std::make_shared<const std::string>(
        fmt::format("{{\"type\":\"{}\",\"rows\":{},\"state\":{}}}", final ? "final" : "update", rows.dump(), *stateText));
    return std::make_pair(update, stateText);
  };

  while (gStop.load() == 0) {
    const auto now = Clock::now();
    if (now >= nextPublish) {
      auto [update, st] = buildUpdate(false);
      server.publish(update, st);
      nextPublish += period;
      if (nextPublish < now) nextPublish = now + period;  // a stall does not cause a burst of publishes
      const bool ended = (*source)->info().ended;
      if (ended && !endedShown) {
        endedShown = true;
        if (!o.quiet) std::fprintf(stderr, "adcs-bench watch: replay finished (%llu frames); %s\n",
                                   static_cast<unsigned long long>(state.frames()),
                                   o.exitAtEnd ? "exiting" : "still serving the page; ^C to stop");
        if (o.exitAtEnd) break;
      }
      continue;
    }
    auto rx = (*source)->next(nextPublish - now);
    if (!rx) continue;
    state.onFrame(rx->frame, rx->timestamp_ns);
    for (auto& row : state.takeClosedRows()) {
      if (const auto seq = history.offer(Series::Telemetry, row)) telemetryDelta.rows.push_back(rowJson(seq, row));
    }
  }
  // Frames still queued in the socket (the run's last cycles, when the harness stops us after the
  // plant) belong in the last state: drain them, bounded in time.
  if (first.kind == "live") {
    const auto until = Clock::now() + std::chrono::milliseconds(500);
    while (Clock::now() < until) {
      auto rx = (*source)->next(std::chrono::nanoseconds(0));
      if (!rx) break;
      state.onFrame(rx->frame, rx->timestamp_ns);
    }
    for (auto& row : state.takeClosedRows()) {
      if (const auto seq = history.offer(Series::Telemetry, row)) telemetryDelta.rows.push_back(rowJson(seq, row));
    }
  }
  // The last state to every client, then a normal close (the page then says the source ended).
  auto [last, st] = buildUpdate(true);
  server.publish(last, st);
  server.close(last);
  // Linger: the WebSockets close after their last write, and a page that fetches the history right
  // now (it had missed an update) still gets it.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  work.reset();
  io.stop();
  serverThread.join();
  if (!o.quiet) std::fprintf(stderr, "adcs-bench watch: stopped after %llu frames (%llu decode errors)\n",
                             static_cast<unsigned long long>(state.frames()), static_cast<unsigned long long>(state.decodeErrors()));
  return 0;
}

}  // namespace adcs::bench::watch
