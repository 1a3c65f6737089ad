# tests/watch: `adcs-bench watch` (bench/watch, issue 17).
add_executable(test_watch_state test_watch_state.cpp)
target_link_libraries(test_watch_state PRIVATE adcs_bench_watch_state GTest::gtest_main)
adcs_set_warnings(test_watch_state)
gtest_discover_tests(test_watch_state PROPERTIES LABELS unit)

# The page in headless Chromium (browser_check.py; exit 77 = skipped when chromium/python3-websocket are
# missing): a scaled-time run with --watch (~25 s), and a replay of a lock-step run's bus.log (~15 s).
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  foreach(mode live replay)
    add_test(NAME watch_browser_${mode}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.py ${mode} --bench $<TARGET_FILE:adcs-bench>
              --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/watch_browser_${mode})
    set_tests_properties(watch_browser_${mode} PROPERTIES LABELS "integration;browser" TIMEOUT 240 SKIP_RETURN_CODE 77)
  endforeach()
endif()

# watch on a live vcan0 beside a scaled run (a QEMU guest when the host has no vcan0).
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  add_test(NAME vcan_watch_live
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout 600 --
            ${CMAKE_CURRENT_SOURCE_DIR}/vcan_watch_live.sh $<TARGET_FILE:adcs-bench> ${PROJECT_SOURCE_DIR})
  set_tests_properties(vcan_watch_live PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)
endif()
