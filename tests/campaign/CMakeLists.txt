# tests/campaign: Monte Carlo campaigns and gain tuning (bench/campaign, issue 7).
add_executable(test_campaign_units test_dispersions.cpp test_nelder_mead.cpp test_campaign_units.cpp)
target_link_libraries(test_campaign_units PRIVATE adcs_bench_campaign GTest::gtest_main)
target_compile_definitions(test_campaign_units PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ADCS_SPACECRAFT_DIR="${PROJECT_SOURCE_DIR}/config/spacecraft")
adcs_set_warnings(test_campaign_units)
gtest_discover_tests(test_campaign_units PROPERTIES LABELS unit)
