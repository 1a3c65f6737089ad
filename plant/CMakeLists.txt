# plant/: the truth simulation as a pure library (adcs_plant) and its TOML loader (adcs_plant_config).
# Sources are listed explicitly; see docs/plant.md.
add_library(adcs_plant INTERFACE)
target_include_directories(adcs_plant INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_plant INTERFACE Eigen3::Eigen tl::expected)
