#pragma once
// Boost.Asio integration for any Bus: waits asynchronously until the bus's pollFd() is readable, then
// the handler calls bus.receive(0) until it returns nullopt. The descriptor stays owned by the bus.
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {

class AsioBusWaiter {
 public:
  AsioBusWaiter(boost::asio::io_context& io, Bus& bus) : descriptor_(io, bus.pollFd()) {}
  ~AsioBusWaiter() { descriptor_.release(); }  // the bus closes its own fd
  AsioBusWaiter(const AsioBusWaiter&) = delete;
  AsioBusWaiter& operator=(const AsioBusWaiter&) = delete;

  // handler(const boost::system::error_code&)
  template <typename Handler>
  void asyncWaitReadable(Handler&& handler) {
    descriptor_.async_wait(boost::asio::posix::stream_descriptor::wait_read, std::forward<Handler>(handler));
  }
  void cancel() { descriptor_.cancel(); }

 private:
  boost::asio::posix::stream_descriptor descriptor_;
};

}  // namespace adcs::protocol::transport
