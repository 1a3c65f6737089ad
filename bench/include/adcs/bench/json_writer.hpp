#pragma once
// JSON of the bench (metrics.json, campaign.json, tune.json, the tools' --json output): a streaming-style
// builder over nlohmann::ordered_json (Debian nlohmann-json3-dev; members keep the order they are written
// in), and the reading of a JSON file. The library does all parsing, escaping and number formatting;
// non-finite numbers become null. adcs-plantd and adcs-fsw write their stats files with the same library
// and the same dump settings (kJsonIndent, invalid UTF-8 replaced instead of thrown).
#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

namespace adcs::bench {

using Json = nlohmann::ordered_json;
constexpr int kJsonIndent = 2;

// The document as text, indented, ending in a newline-free closing brace; never throws.
inline std::string dumpJson(const Json& j) {
  return j.dump(kJsonIndent, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The whole file parsed; an error names the file and the parser's reason.
inline tl::expected<Json, std::string> readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return tl::make_unexpected(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return Json::parse(ss.str());
  } catch (const Json::exception& e) {  // the reason names the byte offset and what was expected
    return tl::make_unexpected(path + ": " + e.what());
  }
}

// The number member `key` of the object in `path`; nullopt when the file, the member or a number is missing.
inline std::optional<double> readJsonNumber(const std::string& path, const std::string& key) {
  const auto j = readJsonFile(path);
  if (!j || !j->is_object()) return std::nullopt;
  const auto it = j->find(key);
  if (it == j->end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// Builds a document member by member, in the order written: begin/end nest objects and arrays, value()
// adds a member (in an object) or an element (in an array; the key is then ignored).
class JsonWriter {
 public:
  JsonWriter& beginObject(std::string_view key = {}) { return open(key, Json::object()); }
  JsonWriter& endObject() { return close(); }
  JsonWriter& beginArray(std::string_view key = {}) { return open(key, Json::array()); }
  JsonWriter& endArray() { return close(); }

  JsonWriter& value(std::string_view key, double v) { return add(key, Json(v)); }  // NaN, inf -> null
  JsonWriter& value(std::string_view key, std::optional<double> v) { return add(key, v ? Json(*v) : Json()); }
  JsonWriter& value(std::string_view key, std::uint64_t v) { return add(key, Json(v)); }
  JsonWriter& value(std::string_view key, std::int64_t v) { return add(key, Json(v)); }
  JsonWriter& value(std::string_view key, bool v) { return add(key, Json(v)); }
  JsonWriter& value(std::string_view key, std::string_view v) { return add(key, Json(std::string(v))); }
  JsonWriter& value(std::string_view key, const char* v) { return value(key, std::string_view(v)); }
  // Embeds a JSON document given as text (e.g. a child's stats file); empty or invalid text -> null.
  JsonWriter& raw(std::string_view key, std::string_view json) {
    Json j = json.empty() ? Json() : Json::parse(json, nullptr, false);
    return add(key, j.is_discarded() ? Json() : std::move(j));
  }
  JsonWriter& json(std::string_view key, Json j) { return add(key, std::move(j)); }

  const Json& document() const { return root_; }
  std::string str() const { return dumpJson(root_); }

 private:
  Json* current() { return stack_.empty() ? nullptr : stack_.back(); }
  JsonWriter& add(std::string_view key, Json v) {
    Json* c = current();
    if (c == nullptr) {
      root_ = std::move(v);
    } else if (c->is_array()) {
      c->push_back(std::move(v));
    } else {
      (*c)[std::string(key)] = std::move(v);
    }
    return *this;
  }
  JsonWriter& open(std::string_view key, Json empty) {
    Json* c = current();
    Json* child = nullptr;
    if (c == nullptr) {
      root_ = std::move(empty);
      child = &root_;
    } else if (c->is_array()) {
      c->push_back(std::move(empty));
      child = &c->back();
    } else {
      Json& slot = (*c)[std::string(key)];
      slot = std::move(empty);
      child = &slot;
    }
    stack_.push_back(child);
    return *this;
  }
  JsonWriter& close() {
    if (!stack_.empty()) stack_.pop_back();
    return *this;
  }

  Json root_;
  std::vector<Json*> stack_;  // pointers stay valid: a container is only appended to while it is on top
};

}  // namespace adcs::bench
