# adcs_protocol_faults: the fault-injecting bus decorator over any transport Bus, its seeded fault plan,
# the TOML / command-line parsers and the fault event log (docs/reliability.md).
add_library(adcs_protocol_faults STATIC
  src/fault_plan.cpp
  src/faulty_bus.cpp)
target_include_directories(adcs_protocol_faults PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_protocol_faults PUBLIC adcs_protocol_transport tl::expected PkgConfig::TOMLPP)
target_compile_features(adcs_protocol_faults PUBLIC cxx_std_20)
adcs_set_warnings(adcs_protocol_faults)
