#pragma once
// `--truth PATH`: follows the plant's truth.csv while the plant writes it (daemon/truth_csv: header,
// then one row per truth period; stdio-buffered, so rows arrive in blocks of a few kB) and turns each
// complete row into the truth attitude and the two JNANAM errors (bench/metrics.hpp definitions):
// performance e_p = rotation vector of q_BI,true * conj(q_ref) with q_ref the nadir profile from r, v;
// knowledge e_k = rotation vector of q_BI,true * conj(q_BI,est) with the estimate the ADCS sent in the
// same cycle (t_s of the row = bus time of the cycle: both count control periods from the run's first
// SYNC, so the watch must have seen the run from its start, as `run --watch` and `--replay` do).
// A partial last line waits for its end; a line that does not parse is counted and skipped.
#include <cstdint>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adcs/bench/metrics.hpp"

namespace adcs::bench::watch {

struct TruthRow {
  double t_s = 0.0;
  Quat q_BI{1, 0, 0, 0};
  double sunFraction = 1.0;
  Vec3 ape_deg{};          // per axis
  double apeAngle_deg = 0.0;
  std::optional<Vec3> ake_deg;
  std::optional<double> akeAngle_deg;
};

class TruthFollower {
 public:
  // estimateAt(t_s): the valid ADCS estimate of the cycle at bus time t_s, if any.
  using EstimateLookup = std::function<std::optional<Quat>(double t_s)>;
  TruthFollower(std::string path, OrbitFrame frame, EstimateLookup estimateAt);

  // Reads what the plant has written since the last call; returns the new rows.
  std::vector<TruthRow> poll();
  static const std::vector<std::string>& rowColumns();
  static std::vector<double> toRow(const TruthRow& r);
  const std::optional<TruthRow>& latest() const { return latest_; }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t badLines() const { return badLines_; }
  const std::string& status() const { return status_; }
  const std::string& path() const { return path_; }

 private:
  std::optional<TruthRow> parse(const std::string& line);
  std::string path_;
  OrbitFrame frame_;
  EstimateLookup estimateAt_;
  std::ifstream in_;
  std::string partial_;
  bool haveHeader_ = false;
  std::vector<int> at_;  // column positions of the needed fields
  std::optional<TruthRow> latest_;
  std::uint64_t rows_ = 0;
  std::uint64_t badLines_ = 0;
  std::string status_ = "waiting for the file";
};

}  // namespace adcs::bench::watch
