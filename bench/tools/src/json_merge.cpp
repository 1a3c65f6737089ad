#include "adcs/bench/tools/json_merge.hpp"

#include <algorithm>
#include <cctype>

#include "adcs/bench/json_writer.hpp"

namespace adcs::bench::tools {

tl::expected<std::string, std::string> mergeTopLevelMember(std::string_view json, std::string_view key,
                                                           std::string_view valueJson) {
  const bool blank = std::all_of(json.begin(), json.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
  Json doc = blank ? Json::object() : Json::parse(json, nullptr, false);
  if (doc.is_discarded()) return tl::make_unexpected(std::string("metrics.json: not valid JSON"));
  if (!doc.is_object()) return tl::make_unexpected(std::string("metrics.json: the top level is not an object"));
  Json value = Json::parse(valueJson, nullptr, false);
  if (value.is_discarded()) return tl::make_unexpected(std::string("the merged member is not valid JSON (a bug)"));
  doc[std::string(key)] = std::move(value);  // an existing member keeps its position
  return dumpJson(doc) + "\n";
}

}  // namespace adcs::bench::tools
