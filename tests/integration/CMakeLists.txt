# tests/integration: the processes' own building blocks (label unit) and the closed loop (label integration).

add_executable(test_daemon_pacing test_daemon_pacing.cpp)
target_link_libraries(test_daemon_pacing PRIVATE adcs_daemon_support GTest::gtest_main)
adcs_set_warnings(test_daemon_pacing)
gtest_discover_tests(test_daemon_pacing PROPERTIES LABELS unit)

add_executable(test_fsw_executive test_fsw_executive.cpp)
target_link_libraries(test_fsw_executive PRIVATE adcs_fsw_executive GTest::gtest_main)
adcs_set_warnings(test_fsw_executive)
gtest_discover_tests(test_fsw_executive PROPERTIES LABELS unit)

add_executable(test_bench_units test_bench_metrics.cpp test_bench_child_process.cpp)
target_link_libraries(test_bench_units PRIVATE adcs_bench_support GTest::gtest_main)
adcs_set_warnings(test_bench_units)
gtest_discover_tests(test_bench_units PROPERTIES LABELS unit)
