#pragma once
// The fields of one line of the run directory's CSV files (truth.csv and friends: plain comma-separated
// numbers and names, no quoting), as views into the line. Shared by the run-directory reader and the
// watch's truth follower.
#include <string_view>
#include <vector>

namespace adcs::bench {

inline std::vector<std::string_view> splitCommas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = line.find(',', start);
    out.push_back(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) return out;
    start = c + 1;
  }
}

}  // namespace adcs::bench
