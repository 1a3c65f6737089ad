// A recorded bus.log as a conformance Trace (passive mode; log_trace.hpp says who sent what and which
// marks are derived).
#include "adcs/bench/conformance/log_trace.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "adcs/bench/json_writer.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "check_helpers.hpp"

namespace adcs::bench::conformance {
namespace p = adcs::protocol;
using detail::producedBy;

namespace {

constexpr std::uint32_t kAdcsNode = 0x10;

// Which party sent the frame (log_trace.hpp): the fsw, the plant, or nobody (error frames).
enum class Party : std::uint8_t { Fsw, Plant, None };
Party partyOf(const p::CanFrame& f) {
  if (f.error) return Party::None;
  if (producedBy(Target::Fsw, f.id)) return Party::Fsw;
  if (producedBy(Target::Plant, f.id)) return Party::Plant;
  return (f.id & 0x7Fu) == kAdcsNode ? Party::Fsw : Party::Plant;
}

// "(1688256000.100000) ..." -> ns since 1970, exactly (a double holds only ~0.2 us at this magnitude).
std::optional<std::int64_t> timestampNs(std::string_view line) {
  const auto open = line.find_first_not_of(" \t");
  if (open == std::string_view::npos || line[open] != '(') return std::nullopt;
  const auto close = line.find(')', open);
  if (close == std::string_view::npos) return std::nullopt;
  const std::string_view ts = line.substr(open + 1, close - open - 1);
  const auto dot = ts.find('.');
  const std::string_view secs = ts.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view{} : ts.substr(dot + 1);
  if (secs.empty() || frac.size() > 9) return std::nullopt;
  std::int64_t s = 0, f = 0;
  if (std::from_chars(secs.data(), secs.data() + secs.size(), s).ptr != secs.data() + secs.size()) return std::nullopt;
  if (!frac.empty() && std::from_chars(frac.data(), frac.data() + frac.size(), f).ptr != frac.data() + frac.size()) return std::nullopt;
  for (std::size_t i = frac.size(); i < 9; ++i) f *= 10;
  return s * 1'000'000'000 + f;
}

bool isNmtFor(const p::CanFrame& f, std::uint8_t command) {
  return !f.extended && !f.rtr && !f.error && f.id == p::cob::kNmt && f.dlc == 2 && f.data[0] == command &&
         (f.data[1] == 0 || f.data[1] == kAdcsNode);
}

void deriveMarks(Trace& t) {
  if (t.frames.empty()) return;
  const std::int64_t begin = t.frames.front().t_ns;
  const std::int64_t end = t.frames.back().t_ns + 1;
  t.marks.push_back({"begin", begin});
  if (t.target == Target::Fsw) {
    std::optional<std::int64_t> start;
    for (const auto& f : t.frames) {
      if (!f.fromTool) continue;
      if (isNmtFor(f.frame, 0x01)) {
        start = f.t_ns;
        break;
      }
    }
    if (!start) {
      for (const auto& f : t.frames) {
        if (!f.fromTool && !f.frame.extended && f.frame.id == p::cob::kMtqCommand) {
          start = f.t_ns;
          break;
        }
      }
    }
    if (start) {
      std::int64_t stop = end;
      for (const auto& f : t.frames) {
        if (f.t_ns <= *start || !f.fromTool) continue;
        if (isNmtFor(f.frame, 0x02) || isNmtFor(f.frame, 0x80) || isNmtFor(f.frame, 0x81) || isNmtFor(f.frame, 0x82)) {
          stop = f.t_ns;
          break;
        }
      }
      t.marks.push_back({"nmt.start", *start});
      t.marks.push_back({"op.begin", *start});
      t.marks.push_back({"op.end", stop});
    }
  } else {
    t.marks.push_back({"op.begin", begin});
    t.marks.push_back({"op.end", end});
    t.marks.push_back({"nodes.stop", end});
    int boots = 0;
    for (const auto& f : t.frames) {
      const auto& fr = f.frame;
      if (f.fromTool && !fr.extended && !fr.rtr && fr.id == p::heartbeatCobId(p::NodeId::Adcs) && fr.dlc == 1 && fr.data[0] == 0x00) {
        t.marks.push_back({boots == 0 ? "adcs.bootup" : "adcs.restart", f.t_ns - 1});
        if (++boots == 2) break;
      }
    }
  }
  t.marks.push_back({"end", end});
}

}  // namespace

tl::expected<Trace, std::string> traceFromLogText(std::string_view text, const std::string& name, const LogTraceOptions& o) {
  Trace t;
  t.target = o.target;
  t.options = o.checks;
  t.recorded = true;
  t.clock = o.clock.value_or(LogClock::Unknown);
  if (o.clock) t.clockSource = "--clock";
  LogCounts n;
  std::size_t lineNo = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    const bool lastLine = nl == std::string_view::npos;
    std::string_view line = text.substr(pos, lastLine ? std::string_view::npos : nl - pos);
    pos = lastLine ? text.size() : nl + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (line.front() == '#') continue;  // comments (conformance --dump writes its marks so)
    const auto excerpt = [&] { return std::string(line.substr(0, 60)) + (line.size() > 60 ? "..." : ""); };
    const auto ts = timestampNs(line);
    if (!ts) {
      // A recorder killed mid-line can cut the timestamp as well as the frame: the same hint for both.
      return tl::make_unexpected(fmt::format("{}:{}: not a candump -L line: no \"(seconds.fraction)\" timestamp{}: '{}'", name, lineNo,
                                             lastLine ? " - a truncated log?" : "", excerpt()));
    }
    auto parsed = p::parseFrameText(line);
    if (!parsed) {
      return tl::make_unexpected(fmt::format("{}:{}: not a candump -L line ({}){}: '{}'", name, lineNo, p::toString(parsed.error()),
                                             lastLine ? " - a truncated log?" : "", excerpt()));
    }
    const p::CanFrame& fr = parsed->frame;
    const Party party = partyOf(fr);
    const bool standardData = !fr.extended && !fr.rtr && !fr.error;
    ++n.frames;
    if (party == (o.target == Target::Fsw ? Party::Fsw : Party::Plant)) ++n.target;
    if (!standardData) {
      ++n.malformed;
    } else if (!producedBy(Target::Fsw, fr.id) && !producedBy(Target::Plant, fr.id)) {
      ++n.unknownId;
    } else if (const auto dlc = p::expectedDlc(fr.id); !dlc || *dlc != fr.dlc) {
      ++n.malformed;
    } else if (!p::decode(fr)) {
      ++n.undecodable;
    }
    t.frames.push_back(TraceFrame{fr, *ts, party != (o.target == Target::Fsw ? Party::Fsw : Party::Plant)});
  }
  if (t.frames.empty()) return tl::make_unexpected(fmt::format("{}: no frame (an empty log)", name));
  // The checks want time order; a log's order is kept among equal timestamps (lock-step: a whole cycle).
  std::stable_sort(t.frames.begin(), t.frames.end(), [](const TraceFrame& a, const TraceFrame& b) { return a.t_ns < b.t_ns; });
  t.values = {{"log.frames", n.frames}, {"log.target", n.target}, {"log.unknown_id", n.unknownId},
              {"log.malformed", n.malformed}, {"log.undecodable", n.undecodable}};
  deriveMarks(t);
  return t;
}

std::optional<LogClock> clockOfRunDirectory(const std::string& dir, std::string* source) {
  const auto file = std::filesystem::path(dir) / "metrics.json";
  const auto doc = readJsonFile(file.string());  // the harness writes `"clock": "lockstep"`
  if (!doc || !doc->is_object()) return std::nullopt;
  const auto it = doc->find("clock");
  if (it == doc->end() || !it->is_string()) return std::nullopt;
  const std::string clock = it->get<std::string>();
  if (clock != "lockstep" && clock != "realtime") return std::nullopt;
  if (source != nullptr) *source = fmt::format("\"clock\": \"{}\" in {}", clock, file.string());
  return clock == "lockstep" ? LogClock::Lockstep : LogClock::Realtime;
}

tl::expected<Trace, std::string> traceFromLogFile(const std::string& path, const LogTraceOptions& o) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return tl::make_unexpected(fmt::format("{}: a directory, not a bus.log", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find('\0') != std::string::npos) return tl::make_unexpected(fmt::format("{}: binary data (a NUL byte), not a candump -L log", path));
  auto t = traceFromLogText(text, path, o);
  if (!t) return t;
  if (!o.clock) {
    std::string source;
    const auto dir = std::filesystem::path(path).parent_path();
    if (const auto c = clockOfRunDirectory(dir.empty() ? std::string(".") : dir.string(), &source)) {
      t->clock = *c;
      t->clockSource = source;
    }
  }
  return t;
}

LogCounts logCounts(const Trace& t) {
  LogCounts n;
  n.frames = t.value("log.frames").value_or(0);
  n.target = t.value("log.target").value_or(0);
  n.unknownId = t.value("log.unknown_id").value_or(0);
  n.malformed = t.value("log.malformed").value_or(0);
  n.undecodable = t.value("log.undecodable").value_or(0);
  return n;
}

std::string formatLogSummary(const Trace& t) {
  const LogCounts n = logCounts(t);
  return fmt::format("log: {} frames, {} from the {}; {} with an unknown COB-ID, {} malformed (RTR, 29-bit, error frame or wrong DLC), "
                     "{} undecodable; clock {}{}\n",
                     n.frames, n.target, toString(t.target), n.unknownId, n.malformed, n.undecodable, toString(t.clock),
                     t.clockSource.empty() ? std::string() : " (" + t.clockSource + ")");
}

}  // namespace adcs::bench::conformance
