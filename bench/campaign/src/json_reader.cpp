#include "adcs/bench/campaign/json_reader.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace adcs::bench::campaign {
namespace {

class Parser {
 public:
  explicit Parser(std::string_view t) : t_(t) {}

  tl::expected<JsonValue, std::string> document() {
    auto v = value(0);
    if (!v) return v;
    skip();
    if (i_ != t_.size()) return fail("trailing characters");
    return v;
  }

 private:
  tl::unexpected<std::string> fail(const char* why) const { return tl::unexpected(fmt::format("offset {}: {}", i_, why)); }
  void skip() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\r' || t_[i_] == '\t')) ++i_;
  }
  bool literal(std::string_view w) {
    if (t_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  tl::expected<JsonValue, std::string> value(int depth) {
    if (depth > 200) return fail("nested too deeply");
    skip();
    if (i_ >= t_.size()) return fail("unexpected end");
    JsonValue v;
    const char c = t_[i_];
    if (c == '{') {
      v.kind = JsonValue::Kind::Object;
      ++i_;
      skip();
      if (i_ < t_.size() && t_[i_] == '}') {
        ++i_;
        return v;
      }
      while (true) {
        skip();
        auto k = str();
        if (!k) return tl::unexpected(k.error());
        skip();
        if (i_ >= t_.size() || t_[i_] != ':') return fail("expected ':'");
        ++i_;
        auto m = value(depth + 1);
        if (!m) return m;
        v.object.insert_or_assign(*k, std::move(*m));
        skip();
        if (i_ < t_.size() && t_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < t_.size() && t_[i_] == '}') {
          ++i_;
          return v;
        }
        return fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.kind = JsonValue::Kind::Array;
      ++i_;
      skip();
      if (i_ < t_.size() && t_[i_] == ']') {
        ++i_;
        return v;
      }
      while (true) {
        auto m = value(depth + 1);
        if (!m) return m;
        v.array.push_back(std::move(*m));
        skip();
        if (i_ < t_.size() && t_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < t_.size() && t_[i_] == ']') {
          ++i_;
          return v;
        }
        return fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      auto s = str();
      if (!s) return tl::unexpected(s.error());
      v.kind = JsonValue::Kind::String;
      v.string = std::move(*s);
      return v;
    }
    if (literal("true")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = true;
      return v;
    }
    if (literal("false")) {
      v.kind = JsonValue::Kind::Bool;
      return v;
    }
    if (literal("null")) return v;
    // Number: -?int frac? exp?
    const std::size_t start = i_;
    if (i_ < t_.size() && t_[i_] == '-') ++i_;
    const auto digits = [&] {
      const std::size_t s = i_;
      while (i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9') ++i_;
      return i_ > s;
    };
    if (!digits()) return fail("expected a value");
    if (i_ < t_.size() && t_[i_] == '.') {
      ++i_;
      if (!digits()) return fail("expected digits after '.'");
    }
    if (i_ < t_.size() && (t_[i_] == 'e' || t_[i_] == 'E')) {
      ++i_;
      if (i_ < t_.size() && (t_[i_] == '+' || t_[i_] == '-')) ++i_;
      if (!digits()) return fail("expected exponent digits");
    }
    const std::string num(t_.substr(start, i_ - start));
    v.kind = JsonValue::Kind::Number;
    v.number = std::strtod(num.c_str(), nullptr);
    return v;
  }

  tl::expected<std::string, std::string> str() {
    if (i_ >= t_.size() || t_[i_] != '"') return fail("expected a string");
    ++i_;
    std::string out;
    while (i_ < t_.size()) {
      const char c = t_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= t_.size()) break;
      const char e = t_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i_ + 4 > t_.size()) return fail("short \\u escape");
          const unsigned cp = static_cast<unsigned>(std::strtoul(std::string(t_.substr(i_, 4)).c_str(), nullptr, 16));
          i_ += 4;
          // UTF-8 of the BMP code point (surrogate pairs are kept as two 3-byte sequences: not needed here).
          if (cp < 0x80) {
            out += static_cast<char>(cp);
          } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          }
          break;
        }
        default: return fail("bad escape");
      }
    }
    return fail("unterminated string");
  }

  std::string_view t_;
  std::size_t i_ = 0;
};

}  // namespace

const JsonValue* JsonValue::find(std::string_view path) const {
  const JsonValue* cur = this;
  while (!path.empty()) {
    const auto dot = path.find('.');
    const std::string_view head = path.substr(0, dot);
    if (cur->kind != Kind::Object) return nullptr;
    const auto it = cur->object.find(head);
    if (it == cur->object.end()) return nullptr;
    cur = &it->second;
    path = dot == std::string_view::npos ? std::string_view{} : path.substr(dot + 1);
  }
  return cur;
}

std::optional<double> JsonValue::numberAt(std::string_view path) const {
  const JsonValue* v = find(path);
  if (v == nullptr || v->kind != Kind::Number) return std::nullopt;
  return v->number;
}

tl::expected<JsonValue, std::string> parseJson(std::string_view text) { return Parser(text).document(); }

tl::expected<JsonValue, std::string> readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::unexpected(fmt::format("{}: cannot open", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  auto v = parseJson(ss.str());
  if (!v) return tl::unexpected(fmt::format("{}: {}", path, v.error()));
  return v;
}

}  // namespace adcs::bench::campaign
