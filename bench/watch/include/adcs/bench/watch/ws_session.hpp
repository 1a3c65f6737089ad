#pragma once
// One WebSocket client of the watch server: latest-only delivery (web_server.hpp). Server thread only.
#include <memory>
#include <string>

#include "adcs/bench/watch/beast.hpp"

namespace adcs::bench::watch {

class WebServer;

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  using Stream = boost::beast::websocket::stream<boost::beast::tcp_stream>;
  WsSession(boost::asio::ip::tcp::socket&& socket, WebServer& server);
  ~WsSession();
  // Completes the handshake of the upgrade request `req`, then sends the latest state.
  void run(boost::beast::http::request<boost::beast::http::string_body> req);
  // A new update: written now, or kept as the one waiting (replacing, and counting, an older one).
  void offer(std::shared_ptr<const std::string> msg);
  // Sends `last` (when not null) and closes the connection normally.
  void finish(std::shared_ptr<const std::string> last);

 private:
  void write(std::shared_ptr<const std::string> msg);
  void read();
  Stream ws_;
  WebServer& server_;
  boost::beast::flat_buffer in_;
  std::shared_ptr<const std::string> writing_, pending_;
  bool open_ = false;
  bool closeAfterWrite_ = false;
  bool closed_ = false;
};

}  // namespace adcs::bench::watch
