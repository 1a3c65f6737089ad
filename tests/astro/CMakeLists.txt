# tests/astro: acceptance and unit tests of adcs_astro against published references.
set(ADCS_ASTRO_TESTS
  test_astro_sgp4
  test_astro_tle
  test_astro_time
  test_astro_frames
  test_astro_igrf
  test_astro_sun_eclipse
)
foreach(t IN LISTS ADCS_ASTRO_TESTS)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE adcs_astro GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE ADCS_TEST_DATA_DIR="${ADCS_TEST_DATA_DIR}"
                                          ADCS_DATA_DIR="${ADCS_DATA_DIR}")
  adcs_set_warnings(${t})
  gtest_discover_tests(${t} PROPERTIES LABELS unit)
endforeach()
