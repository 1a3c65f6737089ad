#include "adcs/bench/campaign/json_reader.hpp"

#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace adcs::bench::campaign {
namespace {

// nlohmann's tree into the campaign's (numbers as double; a duplicate key keeps the last value, as before).
JsonValue convert(const nlohmann::json& j) {
  JsonValue v;
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      v.kind = JsonValue::Kind::Bool;
      v.boolean = j.get<bool>();
      break;
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      v.kind = JsonValue::Kind::Number;
      v.number = j.get<double>();
      break;
    case nlohmann::json::value_t::string:
      v.kind = JsonValue::Kind::String;
      v.string = j.get<std::string>();
      break;
    case nlohmann::json::value_t::array:
      v.kind = JsonValue::Kind::Array;
      v.array.reserve(j.size());
      for (const auto& e : j) v.array.push_back(convert(e));
      break;
    case nlohmann::json::value_t::object:
      v.kind = JsonValue::Kind::Object;
      for (const auto& [k, e] : j.items()) v.object.insert_or_assign(k, convert(e));
      break;
    default:  // null (and binary, which the text parser never produces)
      break;
  }
  return v;
}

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

tl::expected<JsonValue, std::string> parseJson(std::string_view text) {
  try {
    return convert(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    return tl::unexpected(std::string(e.what()));
  }
}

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
