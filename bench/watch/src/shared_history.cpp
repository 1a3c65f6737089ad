#include "adcs/bench/watch/shared_history.hpp"

#include <cmath>

namespace adcs::bench::watch {

SharedHistory::SharedHistory(std::vector<std::string> telemetryColumns, std::vector<std::string> truthColumns,
                             std::size_t capacity)
    : columns_{std::move(telemetryColumns), std::move(truthColumns)},
      history_{DecimatingHistory(capacity), DecimatingHistory(capacity)} {}

std::uint64_t SharedHistory::offer(Series s, const std::vector<double>& row) {
  std::lock_guard lock(mutex_);
  auto& h = history_[static_cast<int>(s)];
  return h.offer(row) ? h.lastSeq() : 0;
}

std::uint64_t SharedHistory::lastSeq(Series s) const {
  std::lock_guard lock(mutex_);
  return history_[static_cast<int>(s)].lastSeq();
}

nlohmann::json rowJson(std::uint64_t seq, const std::vector<double>& row) {
  nlohmann::json r = nlohmann::json::array();
  r.push_back(seq);
  for (double v : row) r.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  return r;
}

nlohmann::json SharedHistory::json(Series s, std::uint64_t after) const {
  std::lock_guard lock(mutex_);
  const auto& h = history_[static_cast<int>(s)];
  nlohmann::json data = nlohmann::json::array();
  for (const auto& r : h.rowsAfter(after)) data.push_back(rowJson(r.seq, r.values));
  return {{"columns", columns_[static_cast<int>(s)]}, {"last_seq", h.lastSeq()}, {"stride", h.stride()},
          {"capacity", h.capacity()}, {"data", std::move(data)}};
}

}  // namespace adcs::bench::watch
