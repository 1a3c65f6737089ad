# bench/: black-box tools over the bus: adcs-bench (run harness, metrics), adcs-obc.

add_library(adcs_bench_support STATIC
  src/child_process.cpp
  src/metrics.cpp)
target_include_directories(adcs_bench_support PUBLIC include)
target_link_libraries(adcs_bench_support PUBLIC tl::expected spdlog::spdlog)
adcs_set_warnings(adcs_bench_support)
