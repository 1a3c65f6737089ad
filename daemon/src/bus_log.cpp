#include "adcs/daemon/bus_log.hpp"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

#include "adcs/protocol/frame_text.hpp"

namespace adcs::daemon {

tl::expected<void, std::string> BusLogWriter::open(const std::string& path, std::string iface) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) return tl::make_unexpected(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
  iface_ = std::move(iface);
  return {};
}

void BusLogWriter::write(const protocol::CanFrame& f, std::int64_t timestampUnix_ns) {
  if (file_ == nullptr) return;
  const std::string line = protocol::formatCandumpLine(f, timestampUnix_ns, iface_);
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fputc('\n', file_);
  ++frames_;
}

void BusLogWriter::flush() {
  if (file_ != nullptr) std::fflush(file_);
}

void BusLogWriter::close() {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace adcs::daemon
