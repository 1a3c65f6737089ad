# tests/faults: the fault-injecting bus decorator (label unit) and the behaviour under faults of the
# closed loop (label integration), docs/reliability.md.
add_executable(test_protocol_faults test_protocol_faults.cpp)
target_link_libraries(test_protocol_faults PRIVATE adcs_protocol_faults GTest::gtest_main)
adcs_set_warnings(test_protocol_faults)
gtest_discover_tests(test_protocol_faults PROPERTIES LABELS unit)
