#pragma once
// adcs_plant_config: toml++ loaders for spacecraft files (config/spacecraft/*.toml) and for the plant
// part of a scenario file. Schema: docs/plant.md "Configuration files". Unknown keys inside the tables
// owned here are an error naming the key; tables owned by other modules ([run], [flight], [obc], [bus])
// and other top-level keys are ignored here (the scenario dispatcher checks them).
#include <filesystem>
#include <string_view>

#include <tl/expected.hpp>
#include <toml++/toml.h>

#include "adcs/plant/config.hpp"
#include "adcs/plant/error.hpp"

namespace adcs::plant {

// Spacecraft file: [spacecraft] [mass] [geometry] [environment] [disturbances] [actuators] [[actuators.coil]]
// [sensors.magnetometer] [sensors.gyroscope] [sensors.sun] [sensors.temperature] [sensors.gnss]
// [sensors.battery].
[[nodiscard]] tl::expected<SpacecraftConfig, ConfigError> loadSpacecraft(const toml::table& table);
[[nodiscard]] tl::expected<SpacecraftConfig, ConfigError> loadSpacecraftFile(const std::filesystem::path& file);

// The directory holding <name>.toml spacecraft files: DATA/config/spacecraft, DATA = $ADCS_HIL_DATA_DIR or
// <executable>/../share/adcs-hil (paths/data_dir.hpp).
[[nodiscard]] std::filesystem::path defaultSpacecraftDir();

// Plant part of a scenario: [spacecraft] (name or file, resolved against spacecraftDir, plus overrides of
// the spacecraft tables [disturbances], [sensors.*], [environment]) [orbit] [epoch] [initial] [integration]
// [models] [[faults.sensor]] [[faults.actuator]] [seed]. Defaults: jnanam, its TLE, the TLE epoch.
// A relative [spacecraft] file is resolved against the scenario file's directory (File variant) or the
// working directory (table variant).
[[nodiscard]] tl::expected<PlantConfig, ConfigError> loadPlantScenario(
    const toml::table& scenario, const std::filesystem::path& spacecraftDir = defaultSpacecraftDir());
[[nodiscard]] tl::expected<PlantConfig, ConfigError> loadPlantScenarioFile(
    const std::filesystem::path& file, const std::filesystem::path& spacecraftDir = defaultSpacecraftDir());

// Parses TOML text (errors carry the parser's line:column).
[[nodiscard]] tl::expected<toml::table, ConfigError> parseToml(std::string_view text, std::string_view sourceName);

}  // namespace adcs::plant
