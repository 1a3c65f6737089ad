# daemon/: the adcs-plantd process (ARCHITECTURE.md). No physics here: it calls plant/ and protocol/.

# Process plumbing with no dependency on the other modules: pacing clocks, truth.csv writer.
add_library(adcs_daemon_support STATIC
  src/clock_spec.cpp
  src/deadline_pacer.cpp
  src/truth_csv.cpp)
target_include_directories(adcs_daemon_support PUBLIC include)
target_link_libraries(adcs_daemon_support PUBLIC tl::expected spdlog::spdlog)
adcs_set_warnings(adcs_daemon_support)
