# tests/bench: the analysis tools of adcs-bench (bench/tools).
add_executable(test_bench_tools
  test_error_metric.cpp
  test_json_merge.cpp
  test_metrics_tool.cpp
  test_report_tool.cpp
  test_busload.cpp
  test_replay.cpp
  test_timing.cpp)
target_link_libraries(test_bench_tools PRIVATE adcs_bench_tools GTest::gtest_main)
target_compile_definitions(test_bench_tools PRIVATE ADCS_BENCH_TOOLS_EXE="$<TARGET_FILE:adcs-bench-tools>"
                                                   ADCS_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
adcs_set_warnings(test_bench_tools)
gtest_discover_tests(test_bench_tools PROPERTIES LABELS unit)

# busload against can-utils' canbusload on a live vcan0 (a QEMU guest when the host has no vcan0).
add_test(NAME vcan_bench_busload_canbusload
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout 600 --
          ${CMAKE_CURRENT_SOURCE_DIR}/vcan_busload_crosscheck.sh $<TARGET_FILE:adcs-bench-tools>)
set_tests_properties(vcan_bench_busload_canbusload PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)

# timing on a live vcan0 with a python-can peer, cyclictest side by side.
add_test(NAME vcan_bench_timing_live
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout 600 --
          ${CMAKE_CURRENT_SOURCE_DIR}/vcan_timing_live.sh $<TARGET_FILE:adcs-bench-tools>)
set_tests_properties(vcan_bench_timing_live PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)
