#include "adcs/paths/data_dir.hpp"

#include <cstdlib>
#include <system_error>

namespace adcs::paths {

std::filesystem::path dataDir() {
  if (const char* env = std::getenv(kDataDirVariable); env != nullptr && *env != '\0') return std::filesystem::path(env);
  std::error_code ec;
  // The kernel's link to the running executable resolves symbolic links of the install (a PATH entry
  // linking to PREFIX/bin/adcs-bench still finds PREFIX/share).
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::filesystem::path("share") / "adcs-hil";
  return (exe.parent_path().parent_path() / "share" / "adcs-hil").lexically_normal();
}

std::filesystem::path dataFile(std::string_view relative) { return dataDir() / std::filesystem::path(relative); }

}  // namespace adcs::paths
