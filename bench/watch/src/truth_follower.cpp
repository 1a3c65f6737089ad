#include "adcs/bench/watch/truth_follower.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include "adcs/bench/csv_fields.hpp"

namespace adcs::bench::watch {

namespace {
constexpr double kDeg = 180.0 / M_PI;
constexpr const char* kNeeded[] = {"t_s",      "q_BI_w",   "q_BI_x",     "q_BI_y",     "q_BI_z",     "r_I_km_x",
                                   "r_I_km_y", "r_I_km_z", "v_I_km_s_x", "v_I_km_s_y", "v_I_km_s_z", "sun_fraction"};
constexpr std::size_t kNeededCount = std::size(kNeeded);

Vec3 degrees(const Vec3& v) { return {v[0] * kDeg, v[1] * kDeg, v[2] * kDeg}; }
double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

TruthFollower::TruthFollower(std::string path, OrbitFrame frame, EstimateLookup estimateAt)
    : path_(std::move(path)), frame_(frame), estimateAt_(std::move(estimateAt)) {}

const std::vector<std::string>& TruthFollower::rowColumns() {
  static const std::vector<std::string> kCols = {"t_s", "true_q_BI_w", "true_q_BI_x", "true_q_BI_y", "true_q_BI_z",
                                                 "ape_x_deg", "ape_y_deg", "ape_z_deg", "ape_deg",
                                                 "ake_x_deg", "ake_y_deg", "ake_z_deg", "ake_deg", "sun_fraction"};
  return kCols;
}

std::vector<double> TruthFollower::toRow(const TruthRow& r) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v = {r.t_s, r.q_BI[0], r.q_BI[1], r.q_BI[2], r.q_BI[3],
                           r.ape_deg[0], r.ape_deg[1], r.ape_deg[2], r.apeAngle_deg};
  for (int i = 0; i < 3; ++i) v.push_back(r.ake_deg ? (*r.ake_deg)[static_cast<std::size_t>(i)] : nan);
  v.push_back(r.akeAngle_deg.value_or(nan));
  v.push_back(r.sunFraction);
  return v;
}

std::optional<TruthRow> TruthFollower::parse(const std::string& line) {
  const auto f = splitCommas(line);
  double v[kNeededCount];
  for (std::size_t i = 0; i < kNeededCount; ++i) {
    const auto col = static_cast<std::size_t>(at_[i]);
    if (col >= f.size()) return std::nullopt;
    const auto s = f[col];
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v[i]);
    if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  }
  TruthRow r;
  r.t_s = v[0];
  r.q_BI = {v[1], v[2], v[3], v[4]};
  const Vec3 r_I{v[5], v[6], v[7]}, v_I{v[8], v[9], v[10]};
  r.sunFraction = v[11];
  const Quat qRef = referenceAttitude(frame_, r_I, v_I);
  const Vec3 ep = rotationVector(quatMultiply(r.q_BI, quatConjugate(qRef)));
  r.ape_deg = degrees(ep);
  r.apeAngle_deg = norm(ep) * kDeg;
  if (estimateAt_) {
    if (const auto est = estimateAt_(r.t_s)) {
      const Vec3 ek = rotationVector(quatMultiply(r.q_BI, quatConjugate(*est)));
      r.ake_deg = degrees(ek);
      r.akeAngle_deg = norm(ek) * kDeg;
    }
  }
  return r;
}

std::vector<TruthRow> TruthFollower::poll() {
  std::vector<TruthRow> out;
  if (!in_.is_open()) {
    in_.open(path_);
    if (!in_.is_open()) return out;  // not written yet: try again next poll
    status_ = "reading";
  }
  in_.clear();  // past EOF from the previous poll: the plant may have written more
  char buf[65536];
  while (true) {
    in_.read(buf, sizeof buf);
    const auto n = in_.gcount();
    if (n <= 0) break;
    partial_.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
      std::string line = partial_.substr(start, nl - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      if (!haveHeader_) {
        haveHeader_ = true;
        std::map<std::string, int> index;
        const auto cols = splitCommas(line);
        for (std::size_t i = 0; i < cols.size(); ++i) index[std::string(cols[i])] = static_cast<int>(i);
        at_.clear();
        for (const char* name : kNeeded) {
          const auto it = index.find(name);
          if (it == index.end()) {
            status_ = std::string("no column '") + name + "' in the header";
            at_.clear();
            break;
          }
          at_.push_back(it->second);
        }
        continue;
      }
      if (at_.size() != kNeededCount) {
        ++badLines_;
        continue;
      }
      if (auto row = parse(line)) {
        ++rows_;
        latest_ = *row;
        out.push_back(*row);
      } else {
        ++badLines_;
      }
    }
    partial_.erase(0, start);
    if (n < static_cast<std::streamsize>(sizeof buf)) break;
  }
  return out;
}

}  // namespace adcs::bench::watch
