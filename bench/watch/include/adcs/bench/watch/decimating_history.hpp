#pragma once
// A bounded history of fixed-width rows that always spans the whole run (docs/bench.md "watch"):
// rows are offered one per control cycle; the history keeps every `stride`-th offered row and, when it
// holds `capacity` rows, drops every other one it holds and doubles the stride. So a 6-orbit run at
// 10 Hz (~340 000 cycles) ends with at most `capacity` rows, evenly spaced, and memory and the page's
// chart work stay bounded however long the run. Each kept row gets a sequence number that never repeats
// (the page asks for the rows after the last one it has; a gap tells it to fetch the whole history).
// Not thread-safe: SharedHistory (shared_history.hpp) puts a mutex around it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace adcs::bench::watch {

struct HistoryRow {
  std::uint64_t seq = 0;
  std::vector<double> values;  // NaN = no value this cycle
};

class DecimatingHistory {
 public:
  explicit DecimatingHistory(std::size_t capacity = 2048);

  // Offers the row of the next cycle; returns true when it was kept.
  bool offer(const std::vector<double>& values);
  // The kept rows with seq > after (all rows for after = 0 when seq starts at 1).
  std::vector<HistoryRow> rowsAfter(std::uint64_t after) const;
  const std::deque<HistoryRow>& rows() const { return rows_; }
  std::uint64_t lastSeq() const { return nextSeq_ - 1; }
  std::uint64_t stride() const { return stride_; }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t offered() const { return offered_; }

 private:
  std::size_t capacity_;
  std::uint64_t stride_ = 1;
  std::uint64_t offered_ = 0;
  std::uint64_t nextSeq_ = 1;
  std::deque<HistoryRow> rows_;
};

}  // namespace adcs::bench::watch
