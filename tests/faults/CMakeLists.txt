# tests/faults: the fault-injecting bus decorator (label unit) and the behaviour under faults of the
# closed loop (label integration), docs/reliability.md.
add_executable(test_protocol_faults test_protocol_faults.cpp)
target_link_libraries(test_protocol_faults PRIVATE adcs_protocol_faults GTest::gtest_main)
adcs_set_warnings(test_protocol_faults)
gtest_discover_tests(test_protocol_faults PROPERTIES LABELS unit)

# The closed loop under faults: plant session + flight executive on a simulated clock (fault_loop.hpp).
if(TARGET adcs_fsw_executive AND TARGET adcs_daemon_session AND TARGET adcs_plant_config)
  add_executable(test_faults_closed_loop test_faults_closed_loop.cpp test_faults_plant_closed_loop.cpp)
  target_link_libraries(test_faults_closed_loop PRIVATE adcs_protocol_faults adcs_daemon_session adcs_plant_config
                        adcs_fsw_executive adcs_fsw_run_options adcs_fsw_param_file PkgConfig::TOMLPP GTest::gtest_main)
  target_compile_definitions(test_faults_closed_loop PRIVATE ADCS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
  adcs_set_warnings(test_faults_closed_loop)
  gtest_discover_tests(test_faults_closed_loop PROPERTIES LABELS integration DISCOVERY_TIMEOUT 30)
endif()

# The soak driver (scripts/soak.sh) and its shortened CI form.
if(TARGET adcs_fsw_executive AND TARGET adcs_daemon_session AND TARGET adcs_plant_config)
  add_executable(faults_soak soak_main.cpp)
  target_link_libraries(faults_soak PRIVATE adcs_protocol_faults adcs_daemon_session adcs_plant_config
                        adcs_fsw_executive adcs_fsw_run_options adcs_fsw_param_file PkgConfig::TOMLPP)
  target_compile_definitions(faults_soak PRIVATE ADCS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
  adcs_set_warnings(faults_soak)
  add_test(NAME test_faults_soak_short
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/soak.sh --short --bin $<TARGET_FILE:faults_soak>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/soak-short)
  set_tests_properties(test_faults_soak_short PROPERTIES LABELS integration TIMEOUT 600)
endif()
