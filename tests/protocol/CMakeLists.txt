# tests/protocol: the ICD codec (GoogleTest, label unit) and the DBC cross-check with canmatrix.
add_executable(test_protocol_codec
  test_codec_golden.cpp
  test_codec_bad_input.cpp
  test_codec_roundtrip.cpp
  test_sync_schedule_text.cpp)
target_link_libraries(test_protocol_codec PRIVATE adcs_protocol_codec GTest::gtest_main)
adcs_set_warnings(test_protocol_codec)
gtest_discover_tests(test_protocol_codec PROPERTIES LABELS unit)

add_executable(test_protocol_sdo test_sdo.cpp test_tle_validator.cpp)
target_link_libraries(test_protocol_sdo PRIVATE adcs_protocol_codec GTest::gtest_main)
target_compile_definitions(test_protocol_sdo PRIVATE ADCS_TEST_DATA_DIR="${ADCS_TEST_DATA_DIR}")
adcs_set_warnings(test_protocol_sdo)
gtest_discover_tests(test_protocol_sdo PROPERTIES LABELS unit)
