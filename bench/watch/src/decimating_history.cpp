#include "adcs/bench/watch/decimating_history.hpp"

#include <algorithm>
#include <iterator>

namespace adcs::bench::watch {

DecimatingHistory::DecimatingHistory(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 4)) {}

bool DecimatingHistory::offer(const std::vector<double>& values) {
  const std::uint64_t index = offered_++;
  if (index % stride_ != 0) return false;
  if (rows_.size() >= capacity_) {
    // Keep the rows whose cycle index is a multiple of the doubled stride: with rows at 0, s, 2s, ...
    // those are the even positions, so the survivors stay evenly spaced.
    std::deque<HistoryRow> kept;
    for (std::size_t i = 0; i < rows_.size(); i += 2) kept.push_back(std::move(rows_[i]));
    rows_ = std::move(kept);
    stride_ *= 2;
    if (index % stride_ != 0) return false;
  }
  rows_.push_back(HistoryRow{nextSeq_++, values});
  return true;
}

std::vector<HistoryRow> DecimatingHistory::rowsAfter(std::uint64_t after) const {
  std::vector<HistoryRow> out;
  auto it = std::upper_bound(rows_.begin(), rows_.end(), after,
                             [](std::uint64_t s, const HistoryRow& r) { return s < r.seq; });
  // Row by row rather than vector::assign(deque iterators): GCC 12 -O3 inlines the latter into a copy
  // loop it flags with a false -Wnull-dereference (an error under CI's -Werror).
  out.reserve(static_cast<std::size_t>(std::distance(it, rows_.end())));
  for (; it != rows_.end(); ++it) out.push_back(*it);
  return out;
}

}  // namespace adcs::bench::watch
