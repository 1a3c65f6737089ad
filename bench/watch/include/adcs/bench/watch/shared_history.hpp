#pragma once
// The chart histories shared by the bus reader (which appends) and the HTTP server (which serves
// /api/history to a page that starts or lost updates): two DecimatingHistory under one mutex, held for
// an append or a serialisation only, never across I/O.
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adcs/bench/watch/decimating_history.hpp"

namespace adcs::bench::watch {

enum class Series { Telemetry, Truth };

class SharedHistory {
 public:
  SharedHistory(std::vector<std::string> telemetryColumns, std::vector<std::string> truthColumns, std::size_t capacity);
  // Offers one row; returns its sequence number when kept (0 when the stride skipped it).
  std::uint64_t offer(Series s, const std::vector<double>& row);
  // {"columns": [...], "last_seq": n, "stride": s, "data": [[seq, v...], ...]} of the rows after `after`.
  nlohmann::json json(Series s, std::uint64_t after) const;
  std::uint64_t lastSeq(Series s) const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> columns_[2];
  DecimatingHistory history_[2];
};

// One row as the page reads it: [seq, v0, v1, ...], NaN as null.
nlohmann::json rowJson(std::uint64_t seq, const std::vector<double>& row);

}  // namespace adcs::bench::watch
