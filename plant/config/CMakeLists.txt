# adcs_plant_config: toml++ loader of spacecraft files and of the plant part of scenario files.
add_library(adcs_plant_config STATIC src/config_loader.cpp)
add_library(adcs::plant_config ALIAS adcs_plant_config)
target_include_directories(adcs_plant_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_plant_config PUBLIC adcs_plant PkgConfig::TOMLPP tl::expected PRIVATE adcs_data_paths)
adcs_set_warnings(adcs_plant_config)
