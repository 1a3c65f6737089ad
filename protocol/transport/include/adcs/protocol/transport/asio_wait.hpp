#pragma once
// Boost.Asio integration for any Bus: waits asynchronously until the bus's pollFd() is readable, then
// the handler calls bus.receive(0) until it returns nullopt. The descriptor stays owned by the bus.
// GCC 12 reports -Wnull-dereference inside Boost 1.74's inlined scheduler code (a false positive that the
// system-header rule does not silence once inlined); the diagnostic state is per location, so ignoring it
// around these includes keeps the project's warning set (and -Werror) for our own code. Same for GCC's
// -Wtsan note on Asio's fences in the TSan build.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 11
#pragma GCC diagnostic ignored "-Wtsan"  // Asio's std::atomic_thread_fence under -fsanitize=thread
#endif
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#pragma GCC diagnostic pop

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
