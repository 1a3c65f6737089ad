#include "adcs/bench/watch/http_session.hpp"

#include <chrono>
#include <cstdlib>

#include "adcs/bench/watch/web_server.hpp"
#include "adcs/bench/watch/ws_session.hpp"

namespace adcs::bench::watch {
namespace beast = boost::beast;
namespace http = boost::beast::http;
using nlohmann::json;

namespace {
constexpr std::size_t kMaxBody = 4096;  // a command is a few dozen bytes

// "/api/history?series=truth&after=12" -> path and the value of one query key.
std::string pathOf(std::string_view target) { return std::string(target.substr(0, target.find('?'))); }
std::string queryValue(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view kv = rest.substr(0, amp);
    const auto eq = kv.find('=');
    if (kv.substr(0, eq) == key && eq != std::string_view::npos) return std::string(kv.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return {};
}
}  // namespace

HttpSession::HttpSession(boost::asio::ip::tcp::socket&& socket, WebServer& server)
    : stream_(std::move(socket)), server_(server) {}

void HttpSession::run() { read(); }

void HttpSession::read() {
  req_ = {};
  stream_.expires_after(std::chrono::seconds(30));
  auto parser = std::make_shared<http::request_parser<http::string_body>>();
  parser->body_limit(kMaxBody);
  http::async_read(stream_, buffer_, *parser, [self = shared_from_this(), parser](beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ignored);
      return;
    }
    if (ec) return;
    self->req_ = parser->release();
    self->handle();
  });
}

std::shared_ptr<HttpSession::Response> HttpSession::reply(http::status status, std::string type, std::string body) const {
  auto res = std::make_shared<Response>(status, req_.version());
  res->set(http::field::server, "adcs-bench watch");
  res->set(http::field::content_type, type);
  res->set(http::field::cache_control, "no-store");
  res->keep_alive(req_.keep_alive());
  res->body() = std::move(body);
  res->prepare_payload();
  return res;
}

void HttpSession::send(std::shared_ptr<Response> res) {
  const bool close = res->need_eof();
  http::async_write(stream_, *res, [self = shared_from_this(), res, close](beast::error_code ec, std::size_t) {
    if (ec) return;
    if (close) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ignored);
      return;
    }
    self->read();
  });
}

void HttpSession::handle() {
  const std::string target(req_.target());
  const std::string path = pathOf(target);
  if (beast::websocket::is_upgrade(req_)) {
    if (path != "/ws") return send(reply(http::status::not_found, "text/plain", "no WebSocket here: use /ws\n"));
    if (server_.closing()) return send(reply(http::status::service_unavailable, "text/plain", "watch is stopping\n"));
    stream_.expires_never();
    std::make_shared<WsSession>(stream_.release_socket(), server_)->run(std::move(req_));
    return;
  }
  if (path == "/api/command") {
    if (req_.method() != http::verb::post) return send(reply(http::status::method_not_allowed, "text/plain", "POST only\n"));
    return command();
  }
  if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
    return send(reply(http::status::method_not_allowed, "text/plain", "GET only\n"));
  }
  if (path == "/api/state") {
    const auto s = server_.state();
    return send(reply(http::status::ok, "application/json", s ? *s : std::string("{}")));
  }
  if (path == "/api/history") {
    const Series series = queryValue(target, "series") == "truth" ? Series::Truth : Series::Telemetry;
    const std::string after = queryValue(target, "after");
    const std::uint64_t a = after.empty() ? 0 : std::strtoull(after.c_str(), nullptr, 10);
    return send(reply(http::status::ok, "application/json", server_.history().json(series, a).dump()));
  }
  if (const StaticFile* f = server_.file(path)) return send(reply(http::status::ok, f->contentType, f->body));
  send(reply(http::status::not_found, "text/plain", "not found\n"));
}

void HttpSession::command() {
  CommandHandler* h = server_.commands();
  if (h == nullptr) {
    return send(reply(http::status::forbidden, "application/json",
                      json{{"ok", false}, {"error", "read-only: start watch with --allow-commands to send OBC commands"}}.dump()));
  }
  const auto host = std::string(req_[http::field::host]);
  const auto type = std::string(req_[http::field::content_type]);
  if (!server_.hostAllowed(host) || type.rfind("application/json", 0) != 0) {
    return send(reply(http::status::forbidden, "application/json",
                      json{{"ok", false}, {"error", "commands only from this server's page (Host, JSON body)"}}.dump()));
  }
  json request = json::parse(req_.body(), nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return send(reply(http::status::bad_request, "application/json", json{{"ok", false}, {"error", "body is not a JSON object"}}.dump()));
  }
  auto& io = server_.io();
  h->submit(request, [self = shared_from_this(), &io](int status, json result) {
    boost::asio::post(io, [self, status, result = std::move(result)]() {
      self->send(self->reply(static_cast<http::status>(status), "application/json", result.dump()));
    });
  });
}

}  // namespace adcs::bench::watch
