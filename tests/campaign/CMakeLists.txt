# tests/campaign: Monte Carlo campaigns and gain tuning (bench/campaign, issue 7).
add_executable(test_campaign_units test_dispersions.cpp test_nelder_mead.cpp test_campaign_units.cpp test_slurm_executor.cpp test_nlopt_minimiser.cpp)
target_link_libraries(test_campaign_units PRIVATE adcs_bench_campaign GTest::gtest_main)
target_compile_definitions(test_campaign_units PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ADCS_SPACECRAFT_DIR="${PROJECT_SOURCE_DIR}/config/spacecraft")
adcs_set_warnings(test_campaign_units)
gtest_discover_tests(test_campaign_units PROPERTIES LABELS unit)

# The two subcommands end to end: adcs-bench children running adcs-plantd + adcs-fsw over UDP, lock-step.
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  add_executable(test_campaign_tools test_campaign_tools.cpp)
  target_link_libraries(test_campaign_tools PRIVATE adcs_bench_campaign GTest::gtest_main)
  target_compile_definitions(test_campaign_tools PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ADCS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios" ADCS_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(test_campaign_tools adcs-bench adcs-plantd adcs-fsw)
  adcs_set_warnings(test_campaign_tools)
  gtest_discover_tests(test_campaign_tools PROPERTIES LABELS integration TIMEOUT 300)
endif()

# A real single-node Slurm cluster started by the test (issue 16): the same campaign through
# --executor local and --executor slurm gives identical per-run metrics. Label `slurm` to run it alone:
#   ctest --test-dir build -L slurm --output-on-failure
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  add_test(NAME campaign_slurm_single_node
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} 6 500)
  set_tests_properties(campaign_slurm_single_node PROPERTIES LABELS "slurm;integration" TIMEOUT 400 RUN_SERIAL TRUE)
endif()
