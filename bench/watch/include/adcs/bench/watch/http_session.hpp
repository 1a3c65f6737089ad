#pragma once
// One HTTP connection of the watch server: routes the requests (web_server.hpp), upgrades /ws to a
// WebSocket session. Server thread only.
#include <memory>

#include "adcs/bench/watch/beast.hpp"

namespace adcs::bench::watch {

class WebServer;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;
  HttpSession(boost::asio::ip::tcp::socket&& socket, WebServer& server);
  void run();

 private:
  void read();
  void handle();
  void send(std::shared_ptr<Response> res);
  std::shared_ptr<Response> reply(boost::beast::http::status status, std::string type, std::string body) const;
  void command();

  boost::beast::tcp_stream stream_;
  WebServer& server_;
  boost::beast::flat_buffer buffer_;
  Request req_;
};

}  // namespace adcs::bench::watch
