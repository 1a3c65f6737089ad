# tests/plant: GoogleTest suites of the plant (test_plant_*) and its benchmark (bench_plant).
set(ADCS_PLANT_TESTS convention dynamics disturbances actuators sensors config plant)
foreach(name IN LISTS ADCS_PLANT_TESTS)
  # Listed explicitly; the guard only keeps configure working while files land one by one.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_plant_${name}.cpp)
    add_executable(test_plant_${name} test_plant_${name}.cpp)
    target_link_libraries(test_plant_${name} PRIVATE adcs_plant adcs_plant_config GTest::gtest_main)
    target_compile_definitions(test_plant_${name} PRIVATE ADCS_SPACECRAFT_DIR="${PROJECT_SOURCE_DIR}/config/spacecraft")
    adcs_set_warnings(test_plant_${name})
    gtest_discover_tests(test_plant_${name} PROPERTIES LABELS unit)
  endif()
endforeach()

if(ADCS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_plant.cpp)
  adcs_executable(bench_plant bench_plant.cpp)
  target_link_libraries(bench_plant PRIVATE adcs_plant adcs_plant_config benchmark::benchmark)
endif()
