# flight/app: the adcs-fsw process (SYNC-driven executive, watchdogs, bus I/O). No algorithms here.

# The cycle bookkeeping alone (no dependency on the other modules).
add_library(adcs_fsw_cycle STATIC src/cycle_collector.cpp)
target_include_directories(adcs_fsw_cycle PUBLIC include)
adcs_set_warnings(adcs_fsw_cycle)

# The executive: flight/core + the ICD codec.
add_library(adcs_fsw_executive STATIC
  src/bus_inputs.cpp
  src/executive.cpp)
target_include_directories(adcs_fsw_executive PUBLIC include)
target_link_libraries(adcs_fsw_executive PUBLIC adcs_fsw_cycle adcs_flight_core adcs_protocol_codec spdlog::spdlog)
adcs_set_warnings(adcs_fsw_executive)

# adcs-fsw: defined once the transports and the FlightCore implementation are built.
get_target_property(_adcs_flight_sources adcs_flight_core SOURCES)
if(TARGET adcs_protocol_transport AND "src/flight_core.cpp" IN_LIST _adcs_flight_sources)
  add_executable(adcs-fsw src/fsw_main.cpp src/param_file.cpp)
  target_link_libraries(adcs-fsw PRIVATE adcs_fsw_executive adcs_process_bus PkgConfig::TOMLPP CLI11::CLI11)
  adcs_set_warnings(adcs-fsw)
endif()
