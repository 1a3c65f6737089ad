#pragma once
#include <string>

namespace adcs::plant {

// A configuration error: the offending key (dotted TOML path, e.g. "sensors.gyroscope.range_dps") and
// why it is wrong. Returned by validate() and by the loaders of adcs_plant_config.
struct ConfigError {
  std::string key;
  std::string reason;
  [[nodiscard]] std::string message() const { return key.empty() ? reason : key + ": " + reason; }
};

}  // namespace adcs::plant
