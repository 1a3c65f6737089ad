# The process soak (scripts/soak_processes.py, `scripts/soak.sh --processes`): the shortened CI form of
# issue 8's 24 h lock-step soak of the two real processes. 0.5 simulated hours (18000 cycles) twice over
# the UDP fallback: RSS of adcs-plantd and adcs-fsw flat after the warm-up, counters sane, the rerun
# bit-identical (bus.log payload digest, truth.csv digest). ~10 s. The full 24 h run: docs/reliability.md.
add_test(NAME test_soak_processes_short
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/soak_processes.py --short
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/soak-processes-short)
set_tests_properties(test_soak_processes_short PROPERTIES LABELS integration TIMEOUT 120)

# adcs-bench run --attach against adcs-plantd + adcs-fsw started by hand (the source lives with the other
# process tests in tests/integration; registered here, where the timing/soak work owns its CMake).
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  add_executable(test_bench_attach ${PROJECT_SOURCE_DIR}/tests/integration/test_bench_attach.cpp)
  target_link_libraries(test_bench_attach PRIVATE adcs_bench_run GTest::gtest_main)
  target_compile_definitions(test_bench_attach PRIVATE ADCS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios"
                             ADCS_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(test_bench_attach adcs-bench adcs-plantd adcs-fsw)
  adcs_set_warnings(test_bench_attach)
  gtest_discover_tests(test_bench_attach PROPERTIES LABELS integration DISCOVERY_TIMEOUT 30)
endif()

# Scaling of the plant's cost (dynamics step, IGRF degree) for the performance record (perf-record.sh).
if(ADCS_BUILD_BENCHMARKS)
  adcs_executable(bench_perf_scaling bench_perf_scaling.cpp)
  target_link_libraries(bench_perf_scaling PRIVATE adcs_plant adcs_plant_config adcs_astro benchmark::benchmark)
endif()
