# plant/: the truth simulation as a pure library (adcs_plant: astro + Eigen, no clocks, no logging, no
# I/O) and its TOML loader in a separate target (adcs_plant_config). See docs/plant.md.
add_library(adcs_plant STATIC
  src/rng.cpp
  src/environment.cpp
  src/disturbances.cpp
  src/actuators.cpp
  src/sensors.cpp
  src/plant.cpp
  src/validate.cpp
)
add_library(adcs::plant ALIAS adcs_plant)
target_include_directories(adcs_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_plant PUBLIC adcs_astro Eigen3::Eigen tl::expected)
adcs_set_warnings(adcs_plant)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/config/src/config_loader.cpp)
  add_subdirectory(config)
endif()
