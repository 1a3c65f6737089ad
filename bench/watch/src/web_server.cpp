#include "adcs/bench/watch/web_server.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "adcs/bench/watch/http_session.hpp"
#include "adcs/bench/watch/ws_session.hpp"

namespace adcs::bench::watch {
namespace asio = boost::asio;
using tcp = boost::asio::ip::tcp;

namespace {
std::optional<std::string> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

WebServer::WebServer(asio::io_context& io, ServerOptions options, SharedHistory& history, CommandHandler* commands)
    : io_(io), options_(std::move(options)), history_(history), commands_(commands), acceptor_(io) {}

WebServer::~WebServer() = default;

tl::expected<void, std::string> WebServer::start() {
  struct Spec {
    const char* target;
    std::string path;
    const char* type;
  };
  const Spec specs[] = {
      {"/", options_.webDir + "/index.html", "text/html; charset=utf-8"},
      {"/watch.js", options_.webDir + "/watch.js", "text/javascript; charset=utf-8"},
      {"/watch.css", options_.webDir + "/watch.css", "text/css; charset=utf-8"},
      {"/lib/dygraph.min.js", options_.libDir + "/dygraph.min.js", "text/javascript; charset=utf-8"},
      {"/lib/dygraph.min.css", options_.libDir + "/dygraph.min.css", "text/css; charset=utf-8"},
  };
  for (const auto& s : specs) {
    auto body = readFile(s.path);
    if (!body) {
      return tl::make_unexpected(fmt::format("cannot read {} (the page{}; see --web-dir / --lib-dir)", s.path,
                                             std::string(s.target).rfind("/lib/", 0) == 0
                                                 ? " needs Debian's libjs-dygraphs: scripts/install-deps.sh"
                                                 : "'s files are in bench/watch/web"));
    }
    files_[s.target] = StaticFile{s.type, std::move(*body)};
  }
  boost::system::error_code ec;
  const auto addr = asio::ip::make_address(options_.address, ec);
  if (ec) return tl::make_unexpected(fmt::format("bad --http address '{}': {}", options_.address, ec.message()));
  const tcp::endpoint ep(addr, options_.port);
  acceptor_.open(ep.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(ep, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return tl::make_unexpected(fmt::format("cannot listen on {}:{}: {}", options_.address, options_.port, ec.message()));
  boundPort_ = acceptor_.local_endpoint().port();
  accept();
  return {};
}

void WebServer::accept() {
  acceptor_.async_accept(io_, [this](boost::system::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->run();
    accept();
  });
}

const StaticFile* WebServer::file(const std::string& target) const {
  const auto it = files_.find(target);
  return it == files_.end() ? nullptr : &it->second;
}

bool WebServer::hostAllowed(const std::string& host) const {
  // A command must come from the page this server served: the Host header names this listener (a DNS
  // rebinding page would carry its own host name).
  const std::string port = fmt::format(":{}", boundPort_);
  return host == options_.address + port || host == "localhost" + port || host == "127.0.0.1" + port ||
         host == "[::1]" + port;
}

void WebServer::attach(const std::shared_ptr<WsSession>& s) {
  sessions_[s.get()] = s;
  clients_.store(sessions_.size());
}

void WebServer::detach(WsSession* s) {
  sessions_.erase(s);
  clients_.store(sessions_.size());
}

void WebServer::publish(std::shared_ptr<const std::string> update, std::shared_ptr<const std::string> state) {
  asio::post(io_, [this, update = std::move(update), state = std::move(state)]() mutable {
    state_ = std::move(state);
    for (auto& [ptr, weak] : sessions_) {
      if (auto s = weak.lock()) s->offer(update);
    }
  });
}

void WebServer::close(std::shared_ptr<const std::string> last) {
  asio::post(io_, [this, last = std::move(last)]() {
    closing_ = true;  // the acceptor stays open: HTTP requests of the last second are still served
    for (auto& [ptr, weak] : sessions_) {
      if (auto s = weak.lock()) s->finish(last);
    }
  });
}

}  // namespace adcs::bench::watch
