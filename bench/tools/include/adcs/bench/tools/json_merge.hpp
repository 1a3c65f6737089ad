#pragma once
// Merging one member into metrics.json without clobbering the harness's fields: the document is parsed
// (nlohmann-json), the member `key` is replaced in place, or appended when absent, and the document is
// written again with the bench's dump settings (adcs/bench/json_writer.hpp). Every other member keeps its
// value and its position.
#include <string>
#include <string_view>

#include <tl/expected.hpp>

namespace adcs::bench::tools {

// json: the existing document (empty or only blanks = a new document); it must be an object.
// valueJson: valid JSON text. Returns the merged document, ending in a newline.
tl::expected<std::string, std::string> mergeTopLevelMember(std::string_view json, std::string_view key,
                                                           std::string_view valueJson);

}  // namespace adcs::bench::tools
