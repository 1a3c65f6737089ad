#pragma once
// The campaign's view of a JSON document (the metrics.json files of its runs): nlohmann-json parses
// (RFC 8259), this tree holds the result with numbers as double and offers what the campaign needs,
// look-ups by a dotted path.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

namespace adcs::bench::campaign {

struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue, std::less<>> object;

  // "a.b.c" through nested objects; nullptr when a member is missing.
  const JsonValue* find(std::string_view dottedPath) const;
  // The number at the path; nullopt when missing or not a number (null counts as missing).
  std::optional<double> numberAt(std::string_view dottedPath) const;
};

// Error: nlohmann's parse error (byte offset and reason).
tl::expected<JsonValue, std::string> parseJson(std::string_view text);
tl::expected<JsonValue, std::string> readJsonFile(const std::string& path);

}  // namespace adcs::bench::campaign
