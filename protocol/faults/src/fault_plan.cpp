// Fault plan parsing (fault_plan.hpp): TOML tables and command-line specs, errors naming the bad key.
#include "adcs/protocol/faults/fault_plan.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <set>

namespace adcs::protocol::faults {

namespace {
using Unexpected = tl::unexpected<FaultConfigError>;

FaultConfigError err(std::string_view where, std::string_view key, std::string_view why) {
  std::string m(where);
  if (!key.empty()) m += ": " + std::string(key);
  m += ": " + std::string(why);
  return FaultConfigError{m};
}

const std::map<std::string, FaultKind, std::less<>>& kinds() {
  static const std::map<std::string, FaultKind, std::less<>> m = {
      {"drop", FaultKind::Drop},         {"delay", FaultKind::Delay},           {"duplicate", FaultKind::Duplicate},
      {"reorder", FaultKind::Reorder},   {"corrupt", FaultKind::Corrupt},       {"wrong_dlc", FaultKind::WrongDlc},
      {"babble", FaultKind::Babble},     {"silent", FaultKind::Silent},         {"error_frame", FaultKind::ErrorFrame}};
  return m;
}

// ICD "Nodes".
const std::map<std::string, std::uint8_t, std::less<>>& nodes() {
  static const std::map<std::string, std::uint8_t, std::less<>> m = {
      {"obc", 0x01}, {"adcs", 0x10}, {"bmx160", 0x11}, {"sun_eps", 0x12}, {"mtq", 0x13}, {"gnss", 0x14}};
  return m;
}

const std::set<std::string, std::less<>>& ruleKeys() {
  static const std::set<std::string, std::less<>> s = {"kind",     "direction", "ids",        "node",       "start_s",
                                                       "end_s",    "probability", "burst",    "delay_s",    "jitter_s",
                                                       "dlc",      "bits",      "babble_id",  "babble_dlc", "rate_hz"};
  return s;
}

std::optional<std::int64_t> parseInt(std::string_view s) {
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    s.remove_prefix(2);
    base = 16;
  }
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (ec != std::errc{} || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::optional<double> parseDouble(std::string_view s) {
  if (s == "inf") return std::numeric_limits<double>::infinity();
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// A key's value as text, from TOML or from a spec (one setter for both syntaxes).
tl::expected<void, FaultConfigError> setKey(FaultRule& r, std::string_view key, std::string_view value,
                                            std::string_view where) {
  const auto num = [&](double& out) -> tl::expected<void, FaultConfigError> {
    auto v = parseDouble(value);
    if (!v || std::isnan(*v)) return Unexpected(err(where, key, "must be a number, got '" + std::string(value) + "'"));
    out = *v;
    return {};
  };
  const auto integer = [&](std::int64_t lo, std::int64_t hi) -> tl::expected<std::int64_t, FaultConfigError> {
    auto v = parseInt(value);
    if (!v) return Unexpected(err(where, key, "must be an integer, got '" + std::string(value) + "'"));
    if (*v < lo || *v > hi) {
      return Unexpected(err(where, key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi)));
    }
    return *v;
  };
  if (key == "kind") {
    auto it = kinds().find(value);
    if (it == kinds().end()) {
      return Unexpected(err(where, key, "unknown fault kind '" + std::string(value) +
                                            "' (drop, delay, duplicate, reorder, corrupt, wrong_dlc, babble, silent, error_frame)"));
    }
    r.kind = it->second;
  } else if (key == "direction") {
    if (value == "send") r.direction = Direction::Send;
    else if (value == "receive") r.direction = Direction::Receive;
    else if (value == "both") r.direction = Direction::Both;
    else return Unexpected(err(where, key, "must be send, receive or both"));
  } else if (key == "ids") {
    r.match.ids.clear();
    std::size_t pos = 0;
    while (pos <= value.size()) {
      const std::size_t plus = value.find('+', pos);
      const std::string_view item = value.substr(pos, plus == std::string_view::npos ? std::string_view::npos : plus - pos);
      auto v = parseInt(item);
      if (!v || *v < 0 || *v > static_cast<std::int64_t>(CanFrame::kMaxExtendedId)) {
        std::string why = "'";
        why.append(item).append("' is not a CAN identifier");
        return Unexpected(err(where, key, why));
      }
      r.match.ids.push_back(static_cast<std::uint32_t>(*v));
      if (plus == std::string_view::npos) break;
      pos = plus + 1;
    }
  } else if (key == "node") {
    if (auto it = nodes().find(value); it != nodes().end()) {
      r.match.node = it->second;
    } else {
      auto v = parseInt(value);
      if (!v || *v < 1 || *v > 0x3F) {
        return Unexpected(err(where, key, "must be obc, adcs, bmx160, sun_eps, mtq, gnss or a node ID 1..0x3F"));
      }
      r.match.node = static_cast<std::uint8_t>(*v);
    }
  } else if (key == "start_s") {
    return num(r.start_s);
  } else if (key == "end_s") {
    return num(r.end_s);
  } else if (key == "probability") {
    return num(r.probability);
  } else if (key == "delay_s") {
    return num(r.delay_s);
  } else if (key == "jitter_s") {
    return num(r.jitter_s);
  } else if (key == "rate_hz") {
    return num(r.rate_Hz);
  } else if (key == "burst") {
    auto v = integer(1, 1'000'000);
    if (!v) return Unexpected(v.error());
    r.burst = static_cast<int>(*v);
  } else if (key == "bits") {
    auto v = integer(1, 64);
    if (!v) return Unexpected(v.error());
    r.bits = static_cast<int>(*v);
  } else if (key == "dlc") {
    auto v = integer(0, 15);
    if (!v) return Unexpected(v.error());
    r.dlc = static_cast<std::uint8_t>(*v);
  } else if (key == "babble_dlc") {
    auto v = integer(0, 8);
    if (!v) return Unexpected(v.error());
    r.babbleDlc = static_cast<std::uint8_t>(*v);
  } else if (key == "babble_id") {
    auto v = integer(0, CanFrame::kMaxStandardId);
    if (!v) return Unexpected(v.error());
    r.babbleId = static_cast<std::uint32_t>(*v);
  } else {
    return Unexpected(err(where, key, "unknown key"));
  }
  return {};
}

// TOML value -> the text setKey parses (integers, floats, strings; arrays of them joined with '+').
tl::expected<std::string, FaultConfigError> valueText(const toml::node& n, std::string_view where, std::string_view key) {
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto f = n.as_floating_point()) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", f->get());
    std::string s = b;
    if (s == "inf") return s;
    return s;
  }
  if (auto s = n.as_string()) return s->get();
  if (auto a = n.as_array()) {
    if (key != "ids") return Unexpected(err(where, key, "must not be an array"));
    std::string out;
    for (std::size_t k = 0; k < a->size(); ++k) {
      auto v = valueText(*a->get(k), where, "ids[" + std::to_string(k) + "]");
      if (!v) return v;
      if (!out.empty()) out += '+';
      out += *v;
    }
    if (out.empty()) return Unexpected(err(where, key, "must not be empty"));
    return out;
  }
  return Unexpected(err(where, key, "must be a number or a string"));
}
}  // namespace

std::string_view toString(FaultKind k) {
  switch (k) {
    case FaultKind::Drop: return "drop";
    case FaultKind::Delay: return "delay";
    case FaultKind::Duplicate: return "duplicate";
    case FaultKind::Reorder: return "reorder";
    case FaultKind::Corrupt: return "corrupt";
    case FaultKind::WrongDlc: return "wrong_dlc";
    case FaultKind::Babble: return "babble";
    case FaultKind::Silent: return "silent";
    case FaultKind::ErrorFrame: return "error_frame";
  }
  return "?";
}

std::string_view toString(Direction d) {
  switch (d) {
    case Direction::Send: return "send";
    case Direction::Receive: return "receive";
    case Direction::Both: return "both";
  }
  return "?";
}

bool FrameMatch::matches(const CanFrame& f) const {
  if (!ids.empty()) {
    bool any = false;
    for (auto id : ids) any = any || id == f.id;
    if (!any || f.error) return false;
  }
  if (node != 0) {
    // CiA 301 predefined connection set: COB-ID = function code + node ID (ICD "Conventions"; the ADCS
    // TPDO5 at +0x40 keeps the node in the low 6 bits). NMT, SYNC and TIME carry node 0: never matched.
    if (f.error || f.extended || (f.id & 0x3Fu) != node) return false;
  }
  return true;
}

tl::expected<void, FaultConfigError> validate(const FaultRule& r, std::string_view where) {
  if (!(r.probability >= 0.0 && r.probability <= 1.0)) return Unexpected(err(where, "probability", "must be in 0..1"));
  if (!(r.start_s >= 0.0)) return Unexpected(err(where, "start_s", "must be >= 0"));
  if (!(r.end_s > r.start_s)) return Unexpected(err(where, "end_s", "must be greater than start_s"));
  if (!(r.delay_s >= 0.0) || !std::isfinite(r.delay_s)) return Unexpected(err(where, "delay_s", "must be >= 0 and finite"));
  if (!(r.jitter_s >= 0.0) || !std::isfinite(r.jitter_s)) return Unexpected(err(where, "jitter_s", "must be >= 0 and finite"));
  if (r.kind == FaultKind::Babble) {
    if (!(r.rate_Hz > 0.0 && r.rate_Hz <= 1e6)) return Unexpected(err(where, "rate_hz", "must be in (0, 1e6]"));
    if (!r.match.ids.empty() || r.match.node != 0) {
      return Unexpected(err(where, "ids", "a babble rule injects frames and matches none: use babble_id"));
    }
  }
  if (r.kind == FaultKind::Delay && r.delay_s == 0.0 && r.jitter_s == 0.0) {
    return Unexpected(err(where, "delay_s", "a delay rule needs delay_s or jitter_s > 0"));
  }
  if (r.kind == FaultKind::ErrorFrame && r.direction == Direction::Send) {
    return Unexpected(err(where, "direction", "error frames are injected on receive (a node cannot send one)"));
  }
  return {};
}

tl::expected<FaultRule, FaultConfigError> parseFaultSpec(std::string_view spec, std::string_view where) {
  const std::string w = std::string(where) + " '" + std::string(spec) + "'";
  FaultRule r;
  r.text = std::string(spec);
  const std::size_t colon = spec.find(':');
  const std::string_view kind = spec.substr(0, colon);
  if (auto k = setKey(r, "kind", kind, w); !k) return Unexpected(k.error());
  if (colon != std::string_view::npos) {
    std::string_view rest = spec.substr(colon + 1);
    std::set<std::string, std::less<>> seen;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      const std::size_t eq = item.find('=');
      if (eq == std::string_view::npos) return Unexpected(err(w, item, "expected key=value"));
      const std::string_view key = item.substr(0, eq);
      if (key == "kind") return Unexpected(err(w, key, "the kind goes before ':'"));
      if (!seen.insert(std::string(key)).second) return Unexpected(err(w, key, "given twice"));
      if (auto s = setKey(r, key, item.substr(eq + 1), w); !s) return Unexpected(s.error());
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  if (auto v = validate(r, w); !v) return Unexpected(v.error());
  return r;
}

tl::expected<void, FaultConfigError> applyFaultSpecs(FaultPlan& plan, const std::vector<std::string>& specs,
                                                     std::string_view where) {
  for (const auto& s : specs) {
    const std::string_view sv = s;
    const std::string w = std::string(where) + " '" + s + "'";
    if (sv.rfind("seed=", 0) == 0) {
      auto v = parseInt(sv.substr(5));
      if (!v || *v < 0) return Unexpected(err(w, "seed", "must be a non-negative integer"));
      plan.seed = static_cast<std::uint64_t>(*v);
    } else if (sv.rfind("time_base=", 0) == 0) {
      const auto v = sv.substr(10);
      if (v == "sync") plan.timeBase = TimeBase::Sync;
      else if (v == "clock") plan.timeBase = TimeBase::Clock;
      else return Unexpected(err(w, "time_base", "must be sync or clock"));
    } else if (sv.rfind("period_s=", 0) == 0) {
      auto v = parseDouble(sv.substr(9));
      if (!v || !(*v > 0.0) || !std::isfinite(*v)) return Unexpected(err(w, "period_s", "must be > 0"));
      plan.period_s = *v;
    } else {
      auto r = parseFaultSpec(sv, where);
      if (!r) return Unexpected(r.error());
      plan.rules.push_back(std::move(*r));
    }
  }
  return {};
}

tl::expected<FaultPlan, FaultConfigError> parseFaultPlanToml(const toml::table& table, std::string_view where) {
  FaultPlan plan;
  const std::string w(where);
  for (const auto& [k, v] : table) {
    const std::string_view key = k.str();
    if (key == "seed") {
      auto i = v.as_integer();
      if (!i || i->get() < 0) return Unexpected(err(w, key, "must be a non-negative integer"));
      plan.seed = static_cast<std::uint64_t>(i->get());
    } else if (key == "time_base") {
      auto s = v.as_string();
      if (!s || (s->get() != "sync" && s->get() != "clock")) return Unexpected(err(w, key, "must be \"sync\" or \"clock\""));
      plan.timeBase = s->get() == "sync" ? TimeBase::Sync : TimeBase::Clock;
    } else if (key == "period_s") {
      auto d = v.value<double>();
      if (!d || !(*d > 0.0) || !std::isfinite(*d)) return Unexpected(err(w, key, "must be a number > 0"));
      plan.period_s = *d;
    } else if (key == "rule") {
      const toml::array* a = v.as_array();
      if (!a || !a->is_array_of_tables()) return Unexpected(err(w, key, "must be [[" + w + ".rule]] tables"));
      for (std::size_t n = 0; n < a->size(); ++n) {
        const std::string rw = w + ".rule[" + std::to_string(n) + "]";
        const toml::node* elem = a->get(n);
        const toml::table* tp = elem ? elem->as_table() : nullptr;
        if (!tp) return Unexpected(err(rw, "", "must be a table"));
        const toml::table& t = *tp;
        FaultRule r;
        if (!t.contains("kind")) return Unexpected(err(rw, "kind", "required"));
        std::string text;
        for (const auto& [rk, rv] : t) {
          const std::string_view rkey = rk.str();
          if (!ruleKeys().count(rkey)) return Unexpected(err(rw, rkey, "unknown key"));
          auto s = valueText(rv, rw, rkey);
          if (!s) return Unexpected(s.error());
          if (auto set = setKey(r, rkey, *s, rw); !set) return Unexpected(set.error());
          if (!text.empty()) text.push_back(',');
          text.append(rkey).append("=").append(*s);
        }
        r.text = text;
        if (auto val = validate(r, rw); !val) return Unexpected(val.error());
        plan.rules.push_back(std::move(r));
      }
    } else {
      return Unexpected(err(w, key, "unknown key (seed, time_base, period_s, rule)"));
    }
  }
  return plan;
}

}  // namespace adcs::protocol::faults
