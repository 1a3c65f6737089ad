#pragma once
// A minimal JSON writer for metrics.json and the processes' stats files (no JSON library is among the
// project's Debian dependencies). Produces indented, valid JSON; non-finite numbers become null.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace adcs::bench {

class JsonWriter {
 public:
  JsonWriter& beginObject(std::string_view key = {}) { return open(key, '{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray(std::string_view key = {}) { return open(key, '['); }
  JsonWriter& endArray() { return close(']'); }

  JsonWriter& value(std::string_view key, double v) {
    prefix(key);
    if (std::isfinite(v)) {
      out_ += fmt::format("{:.10g}", v);
    } else {
      out_ += "null";
    }
    return *this;
  }
  JsonWriter& value(std::string_view key, std::optional<double> v) {
    if (v) return value(key, *v);
    prefix(key);
    out_ += "null";
    return *this;
  }
  JsonWriter& value(std::string_view key, std::uint64_t v) {
    prefix(key);
    out_ += fmt::format("{}", v);
    return *this;
  }
  JsonWriter& value(std::string_view key, std::int64_t v) {
    prefix(key);
    out_ += fmt::format("{}", v);
    return *this;
  }
  JsonWriter& value(std::string_view key, bool v) {
    prefix(key);
    out_ += v ? "true" : "false";
    return *this;
  }
  JsonWriter& value(std::string_view key, std::string_view v) {
    prefix(key);
    quote(v);
    return *this;
  }
  JsonWriter& value(std::string_view key, const char* v) { return value(key, std::string_view(v)); }
  // Embeds already valid JSON text (e.g. a child's stats file).
  JsonWriter& raw(std::string_view key, std::string_view json) {
    prefix(key);
    out_ += json.empty() ? std::string_view("null") : json;
    return *this;
  }

  const std::string& str() const { return out_; }

 private:
  JsonWriter& open(std::string_view key, char c) {
    prefix(key);
    out_ += c;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) newline();
    out_ += c;
    return *this;
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  void prefix(std::string_view key) {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
      newline();
    }
    if (!key.empty()) {
      quote(key);
      out_ += ": ";
    }
  }
  void quote(std::string_view s) {
    out_ += '"';
    for (char ch : s) {
      switch (ch) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\t': out_ += "\\t"; break;
        case '\r': out_ += "\\r"; break;
        default:
          if (static_cast<unsigned char>(ch) < 0x20) {
            out_ += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
          } else {
            out_ += ch;
          }
      }
    }
    out_ += '"';
  }

  std::string out_;
  std::vector<bool> first_;
};

}  // namespace adcs::bench
