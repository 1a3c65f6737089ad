#include "adcs/bench/tools/json_merge.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>

#include <fmt/format.h>

namespace adcs::bench::tools {
namespace {

struct Member {
  std::string key;       // decoded enough to compare (escapes kept verbatim)
  std::string_view text; // "key": value, as written
};

class Scanner {
 public:
  explicit Scanner(std::string_view s) : s_(s) {}
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    ws();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool atEnd() {
    ws();
    return i_ >= s_.size();
  }
  // A string literal starting at i_; returns its raw content (between the quotes).
  tl::expected<std::string_view, std::string> string() {
    ws();
    if (i_ >= s_.size() || s_[i_] != '"') return tl::make_unexpected(where("expected a string"));
    const std::size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      ++i_;
    }
    if (i_ >= s_.size()) return tl::make_unexpected(where("unterminated string"));
    return s_.substr(start, i_++ - start);
  }
  // Skips one value (object, array, string, number or literal).
  tl::expected<void, std::string> value() {
    ws();
    if (i_ >= s_.size()) return tl::make_unexpected(where("expected a value"));
    const char c = s_[i_];
    if (c == '"') {
      auto sv = string();
      if (!sv) return tl::make_unexpected(sv.error());
      return {};
    }
    if (c == '{' || c == '[') {
      std::vector<char> stack{c == '{' ? '}' : ']'};
      ++i_;
      while (!stack.empty()) {
        if (i_ >= s_.size()) return tl::make_unexpected(where("unterminated object or array"));
        const char d = s_[i_];
        if (d == '"') {
          auto sv = string();
          if (!sv) return tl::make_unexpected(sv.error());
          continue;
        }
        if (d == '{') stack.push_back('}');
        if (d == '[') stack.push_back(']');
        if (d == '}' || d == ']') {
          if (d != stack.back()) return tl::make_unexpected(where("mismatched bracket"));
          stack.pop_back();
        }
        ++i_;
      }
      return {};
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' || s_[i_] == '+' ||
                              s_[i_] == '.')) {
      ++i_;
    }
    if (i_ == start) return tl::make_unexpected(where("unexpected character"));
    return {};
  }
  std::size_t pos() const { return i_; }
  std::string where(const char* what) const { return fmt::format("metrics.json: {} at offset {}", what, i_); }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

}  // namespace

tl::expected<std::string, std::string> mergeTopLevelMember(std::string_view json, std::string_view key,
                                                           std::string_view valueJson) {
  std::vector<Member> members;
  Scanner sc(json);
  if (!sc.atEnd()) {
    if (!sc.eat('{')) return tl::make_unexpected(sc.where("expected '{'"));
    if (!sc.eat('}')) {
      while (true) {
        sc.ws();
        const std::size_t start = sc.pos();
        auto k = sc.string();
        if (!k) return tl::make_unexpected(k.error());
        if (!sc.eat(':')) return tl::make_unexpected(sc.where("expected ':'"));
        if (auto v = sc.value(); !v) return tl::make_unexpected(v.error());
        members.push_back({std::string(*k), json.substr(start, sc.pos() - start)});
        if (sc.eat(',')) continue;
        if (sc.eat('}')) break;
        return tl::make_unexpected(sc.where("expected ',' or '}'"));
      }
    }
    if (!sc.atEnd()) return tl::make_unexpected(sc.where("text after the top-level object"));
  }
  const std::string replacement = jsonString(key) + ": " + std::string(valueJson);
  std::vector<std::string> parts;
  bool replaced = false;
  for (const auto& m : members) {
    if (m.key != key) {
      parts.emplace_back(m.text);
    } else if (!replaced) {  // a duplicate key keeps only one member, ours
      parts.push_back(replacement);
      replaced = true;
    }
  }
  if (!replaced) parts.push_back(replacement);
  std::string out = "{";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ",\n  " : "\n  ") + parts[i];
  out += "\n}\n";
  return out;
}

std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string("null"); }

}  // namespace adcs::bench::tools
