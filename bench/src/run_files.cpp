#include "adcs/bench/run_files.hpp"

#include <charconv>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "adcs/bench/csv_fields.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"

namespace adcs::bench {
namespace p = adcs::protocol;

namespace {

bool toDouble(std::string_view s, double& v) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && ptr == s.data() + s.size();
}
}  // namespace

tl::expected<std::vector<TruthSample>, std::string> readTruthCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", path));
  std::string header;
  if (!std::getline(in, header)) return tl::make_unexpected(fmt::format("{}: empty file", path));
  const auto cols = splitCommas(header);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < cols.size(); ++i) index[std::string(cols[i])] = i;
  const char* needed[] = {"t_s",          "q_BI_w",       "q_BI_x",       "q_BI_y",     "q_BI_z",
                          "omega_BI_B_x", "omega_BI_B_y", "omega_BI_B_z", "r_I_km_x",   "r_I_km_y",
                          "r_I_km_z",     "v_I_km_s_x",   "v_I_km_s_y",   "v_I_km_s_z", "sun_fraction"};
  std::vector<std::size_t> at;
  for (const char* n : needed) {
    auto it = index.find(n);
    if (it == index.end()) return tl::make_unexpected(fmt::format("{}: no column '{}'", path, n));
    at.push_back(it->second);
  }
  std::vector<TruthSample> rows;
  std::string line;
  std::size_t lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    const auto f = splitCommas(line);
    double v[15];
    for (std::size_t i = 0; i < 15; ++i) {
      if (at[i] >= f.size() || !toDouble(f[at[i]], v[i])) {
        return tl::make_unexpected(fmt::format("{}:{}: bad value in column '{}'", path, lineNo, needed[i]));
      }
    }
    TruthSample s;
    s.t_s = v[0];
    s.q_BI = {v[1], v[2], v[3], v[4]};
    s.omega_BI_B_radps = {v[5], v[6], v[7]};
    s.r_I_km = {v[8], v[9], v[10]};
    s.v_I_kmps = {v[11], v[12], v[13]};
    s.sunFraction = v[14];
    rows.push_back(s);
  }
  return rows;
}

tl::expected<BusLogSummary, std::string> readBusLog(const std::string& path, double period_s, bool keepPayloads) {
  std::ifstream in(path);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", path));
  BusLogSummary s;
  std::string line;
  std::int64_t cycle = -1;
  std::optional<p::AdcsAttitudeEstimate> pendingAttitude;
  std::optional<p::AdcsMode> lastMode;
  std::uint8_t currentSync = 0;
  std::size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    auto parsed = p::parseFrameText(line);
    if (!parsed) {
      return tl::make_unexpected(fmt::format("{}:{}: not a candump -L line ({})", path, lineNo, p::toString(parsed.error())));
    }
    const p::CanFrame& f = parsed->frame;
    ++s.frames;
    if (keepPayloads) s.payloads.push_back(p::formatFrameText(f));
    const auto msg = p::decode(f);
    if (!msg) {
      ++s.decodeErrors;
      continue;
    }
    s.perMessage[std::string(p::messageName(f.id))]++;
    const double t = static_cast<double>(cycle < 0 ? 0 : cycle) * period_s;
    if (const auto* sync = std::get_if<p::Sync>(&*msg)) {
      ++cycle;
      ++s.syncs;
      currentSync = sync->counter;
      pendingAttitude.reset();
    } else if (const auto* att = std::get_if<p::AdcsAttitudeEstimate>(&*msg)) {
      pendingAttitude = *att;
    } else if (const auto* rate = std::get_if<p::AdcsRateEstimate>(&*msg)) {
      if (pendingAttitude && rate->syncCounter == currentSync && rate->estimateValid) {
        s.estimates.push_back({t, pendingAttitude->q_BI});
      }
      pendingAttitude.reset();
      if (!lastMode || *lastMode != rate->mode) {
        lastMode = rate->mode;
        s.modes.push_back({t, static_cast<int>(rate->mode)});
      }
    } else if (std::holds_alternative<p::Emergency>(*msg)) {
      ++s.emcy;
    }
  }
  return s;
}

}  // namespace adcs::bench
