#include "adcs/bench/watch/ws_session.hpp"

#include "adcs/bench/watch/web_server.hpp"

namespace adcs::bench::watch {
namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;

WsSession::WsSession(boost::asio::ip::tcp::socket&& socket, WebServer& server) : ws_(std::move(socket)), server_(server) {}

WsSession::~WsSession() { server_.detach(this); }

void WsSession::run(beast::http::request<beast::http::string_body> req) {
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.text(true);
  ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
    if (ec) return;
    self->open_ = true;
    self->server_.attach(self);
    self->read();
    // Something to show before the next update: the latest state, without rows (the page has just
    // fetched the history).
    if (auto s = self->server_.state()) {
      self->offer(std::make_shared<const std::string>("{\"type\":\"update\",\"state\":" + *s + "}"));
    }
  });
}

void WsSession::read() {
  // The page sends nothing; reading detects its close (and answers pings).
  ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {
      self->closed_ = true;
      return;
    }
    self->in_.consume(self->in_.size());
    self->read();
  });
}

void WsSession::offer(std::shared_ptr<const std::string> msg) {
  if (!open_ || closed_ || closeAfterWrite_) return;
  if (writing_) {
    if (pending_) server_.countDropped();  // the client did not take the previous one in time
    pending_ = std::move(msg);
    return;
  }
  write(std::move(msg));
}

void WsSession::write(std::shared_ptr<const std::string> msg) {
  writing_ = std::move(msg);
  ws_.async_write(boost::asio::buffer(*writing_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->writing_.reset();
    if (ec) {
      self->closed_ = true;
      return;
    }
    self->server_.countServed();
    if (self->pending_) {
      auto next = std::move(self->pending_);
      self->pending_.reset();
      self->write(std::move(next));
    } else if (self->closeAfterWrite_ && !self->closed_) {
      self->closed_ = true;
      self->ws_.async_close(websocket::close_code::normal, [self](beast::error_code) {});
    }
  });
}

void WsSession::finish(std::shared_ptr<const std::string> last) {
  if (!open_ || closed_) return;
  if (last && (last == writing_ || last == pending_)) last.reset();  // already on its way (the last publish)
  if (last) {
    if (writing_) {
      pending_ = std::move(last);
    } else {
      write(std::move(last));
    }
  }
  closeAfterWrite_ = true;
  if (!writing_) {
    closed_ = true;
    ws_.async_close(websocket::close_code::normal, [self = shared_from_this()](beast::error_code) {});
  }
}

}  // namespace adcs::bench::watch
