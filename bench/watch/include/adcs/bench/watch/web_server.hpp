#pragma once
// The watch's HTTP + WebSocket server (Boost.Beast), one thread (run()):
//   GET /                   the page (bench/watch/web/index.html), /watch.js, /watch.css
//   GET /lib/dygraph.min.js the charting library, from Debian's libjs-dygraphs (no CDN, no network)
//   GET /api/state          the latest state (state_json.hpp), for scripts
//   GET /api/history[?series=truth][&after=SEQ]   the chart rows (shared_history.hpp)
//   GET /ws                 WebSocket: one update per publish (10 Hz)
//   POST /api/command       an OBC command, only with --allow-commands (403 otherwise)
// Clients never slow the bus reader: publish() only posts the update to the server thread; each
// WebSocket client holds at most one update waiting behind the one being written, a newer update
// replaces it and counts a drop.
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <tl/expected.hpp>

#include "adcs/bench/watch/beast.hpp"
#include "adcs/bench/watch/command_handler.hpp"
#include "adcs/bench/watch/shared_history.hpp"

namespace adcs::bench::watch {

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8080;
  std::string webDir;     // index.html, watch.js, watch.css
  std::string libDir = "/usr/share/javascript/dygraphs";
};

struct StaticFile {
  std::string contentType;
  std::string body;
};

class WsSession;

class WebServer {
 public:
  WebServer(boost::asio::io_context& io, ServerOptions options, SharedHistory& history, CommandHandler* commands);
  ~WebServer();
  // Loads the static files and binds; a clear one-line error when a file is missing or the port is taken.
  tl::expected<void, std::string> start();
  std::uint16_t port() const { return boundPort_; }

  // Thread-safe. `update` is the WebSocket message, `state` the /api/state body.
  void publish(std::shared_ptr<const std::string> update, std::shared_ptr<const std::string> state);
  // Thread-safe: sends `last` to every client and closes them; no new WebSocket after this (plain HTTP
  // is still served until the io_context stops).
  void close(std::shared_ptr<const std::string> last);

  std::uint64_t clients() const { return clients_.load(); }
  std::uint64_t served() const { return served_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }

  // Used by the sessions (server thread only).
  const StaticFile* file(const std::string& target) const;
  std::shared_ptr<const std::string> state() const { return state_; }
  SharedHistory& history() { return history_; }
  CommandHandler* commands() { return commands_; }
  boost::asio::io_context& io() { return io_; }
  bool hostAllowed(const std::string& host) const;
  void attach(const std::shared_ptr<WsSession>& s);
  void detach(WsSession* s);
  void countServed() { ++served_; }
  bool closing() const { return closing_; }
  void countDropped() { ++dropped_; }

 private:
  void accept();
  boost::asio::io_context& io_;
  ServerOptions options_;
  SharedHistory& history_;
  CommandHandler* commands_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::uint16_t boundPort_ = 0;
  std::map<std::string, StaticFile> files_;
  std::shared_ptr<const std::string> state_;
  std::map<WsSession*, std::weak_ptr<WsSession>> sessions_;
  bool closing_ = false;
  std::atomic<std::uint64_t> clients_{0}, served_{0}, dropped_{0};
};

}  // namespace adcs::bench::watch
