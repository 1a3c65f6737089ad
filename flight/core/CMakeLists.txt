# flight/core: the flight software as a pure library (ARCHITECTURE.md). astro + Eigen only;
# no clock, no I/O, no logging, no heap allocation in the control cycle.
set(ADCS_FLIGHT_CORE_SOURCES
  src/allocation.cpp
  src/attitude.cpp
  src/control.cpp
  src/detumbling.cpp
  src/attitude_determination.cpp
  src/control_stage.cpp
  src/cycle_time.cpp
  src/ephemeris.cpp
  src/ephemeris_stage.cpp
  src/estimator_policy.cpp
  src/flight_core.cpp
  src/guidance.cpp
  src/guidance_stage.cpp
  src/magnetic_lqr.cpp
  src/gyro_thermal.cpp
  src/mekf.cpp
  src/mode_manager.cpp
  src/mode_stage.cpp
  src/obc_commands.cpp
  src/parameter_table.cpp
  src/rate_filter.cpp
  src/residual_dipole.cpp
  src/sensor_processing.cpp
  src/sensor_stage.cpp
  src/sun_gate.cpp
  src/sun_model.cpp
  src/telemetry.cpp
  src/wahba.cpp
)
add_library(adcs_flight_core STATIC ${ADCS_FLIGHT_CORE_SOURCES})
add_library(adcs::flight_core ALIAS adcs_flight_core)
target_include_directories(adcs_flight_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_flight_core PUBLIC adcs_astro Eigen3::Eigen tl::expected)
adcs_set_warnings(adcs_flight_core)
# The cycle's stages are compiled as one translation unit, so the compiler inlines across them as it did
# when step() was one function (docs/performance.md "Issue 13"): per-stage files for the reader, one
# unit for the optimiser. Plain C++ semantics, no LTO (IEEE results unchanged: bus.log byte-identical).
set_target_properties(adcs_flight_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(
  src/flight_core.cpp src/cycle_time.cpp src/sensor_stage.cpp src/ephemeris_stage.cpp src/mode_stage.cpp
  src/attitude_determination.cpp src/estimator_policy.cpp src/sun_model.cpp src/guidance_stage.cpp
  src/control_stage.cpp src/telemetry.cpp
  PROPERTIES UNITY_GROUP pipeline)
