#include "adcs/fsw/param_file.hpp"

#include <charconv>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "adcs/flight/parameter_table.hpp"

namespace adcs::fsw {
namespace f = adcs::flight;

std::string describe(const f::ParamError& e) {
  return fmt::format("{} ({}): {} (value {}, range [{}, {}])", e.field.empty() ? "?" : std::string(e.field), e.id,
                     f::paramErrorCodeName(e.code), e.value, e.min, e.max);
}

tl::expected<void, std::string> applyParameterValue(f::FlightParameters& p, const std::string& name, double v,
                                                    const std::string& where) {
  if (f::findParameter(name) == nullptr) return tl::make_unexpected(fmt::format("{}: unknown flight parameter '{}'", where, name));
  auto r = f::setParameter(p, std::string_view(name), v);
  if (!r) return tl::make_unexpected(fmt::format("{}: {}", where, describe(r.error())));
  return {};
}

namespace {
tl::expected<void, std::string> walk(f::FlightParameters& p, const toml::table& t, const std::string& prefix,
                                     const std::string& file) {
  for (const auto& [k, node] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      if (auto r = walk(p, *sub, name, file); !r) return r;
    } else if (node.is_boolean()) {
      if (auto r = applyParameterValue(p, name, node.value<bool>().value_or(false) ? 1.0 : 0.0, file); !r) return r;
    } else if (node.is_integer() || node.is_floating_point()) {
      if (auto r = applyParameterValue(p, name, node.value<double>().value_or(0.0), file); !r) return r;
    } else {
      return tl::make_unexpected(fmt::format("{}: {}: must be a number", file, name));
    }
  }
  return {};
}
}  // namespace

tl::expected<void, std::string> applyParameterFile(f::FlightParameters& p, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return tl::make_unexpected(fmt::format("{}:{}:{}: {}", path, e.source().begin.line, e.source().begin.column,
                                           e.description()));
  }
  return walk(p, root, "", path);
}

tl::expected<void, std::string> applyParameterAssignment(f::FlightParameters& p, std::string_view a) {
  const auto eq = a.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return tl::make_unexpected(fmt::format("--param '{}': expected name=value", a));
  }
  const std::string name(a.substr(0, eq));
  const std::string_view text = a.substr(eq + 1);
  double v = 0.0;
  if (text == "true") {
    v = 1.0;
  } else if (text == "false") {
    v = 0.0;
  } else {
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || ptr != text.data() + text.size()) {
      return tl::make_unexpected(fmt::format("--param '{}': '{}' is not a number", a, text));
    }
  }
  return applyParameterValue(p, name, v, "--param " + name);
}

}  // namespace adcs::fsw
