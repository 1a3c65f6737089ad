# tests/watch: `adcs-bench watch` (bench/watch, issue 17).
add_executable(test_watch_state test_watch_state.cpp)
target_link_libraries(test_watch_state PRIVATE adcs_bench_watch_state GTest::gtest_main)
adcs_set_warnings(test_watch_state)
gtest_discover_tests(test_watch_state PROPERTIES LABELS unit)
