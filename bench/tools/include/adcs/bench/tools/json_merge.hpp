#pragma once
// Merging one member into metrics.json without clobbering the harness's fields (the project has no JSON
// library among its Debian dependencies): the top-level object is split into members by a small scanner
// that honours strings and nesting; the member `key` is replaced, or appended when absent; every other
// member is kept byte for byte.
#include <string>
#include <string_view>

#include <tl/expected.hpp>

namespace adcs::bench::tools {

// json: the existing document (empty or only blanks = a new document). valueJson: valid JSON text.
tl::expected<std::string, std::string> mergeTopLevelMember(std::string_view json, std::string_view key,
                                                           std::string_view valueJson);

// JSON string literal (quotes and escapes) and number (non-finite -> null, as the harness writes them).
std::string jsonString(std::string_view s);
std::string jsonNumber(double v);

}  // namespace adcs::bench::tools
