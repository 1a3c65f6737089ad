# bench/conformance: the protocol conformance suite, `adcs-bench conformance` (issue 7), live against a peer
# or passive on a recorded bus.log (src/log_trace.cpp). Over the bus only:
# protocol codec + transports, never flight/ or plant/ (ARCHITECTURE.md).
add_library(adcs_bench_conformance STATIC
  src/check_helpers.cpp
  src/checks_common.cpp
  src/checks_fsw.cpp
  src/checks_heartbeat.cpp
  src/checks_plant.cpp
  src/rules.cpp
  src/report.cpp
  src/peer_loop.cpp
  src/fsw_driver.cpp
  src/plant_driver.cpp
  src/log_trace.cpp
  src/conformance_tool.cpp)
target_include_directories(adcs_bench_conformance PUBLIC include)
target_link_libraries(adcs_bench_conformance PUBLIC adcs_protocol_codec adcs_protocol_transport CLI11::CLI11 tl::expected
                                             PRIVATE adcs_bench_support spdlog::spdlog)
adcs_set_warnings(adcs_bench_conformance)

# adcs-bench (bench/CMakeLists.txt) hosts the subcommand.
if(TARGET adcs-bench)
  target_link_libraries(adcs-bench PRIVATE adcs_bench_conformance)
endif()
