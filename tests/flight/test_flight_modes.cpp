// Mode manager: table-driven transitions and non-transitions (JNANAM "Triggers", "ADCS mode sequence").
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/flight/mode_manager.hpp"

using namespace adcs::flight;

namespace {

ModeInputs healthy() {
  ModeInputs in;
  in.dt = 0.1;
  in.batteryUsable = true;
  in.stateOfCharge = 0.8;
  in.detumbleDiagnosticsOk = true;
  in.nominalDiagnosticsOk = true;
  in.estimatorReady = true;
  in.rateMagnitudeValid = true;
  in.rateMagnitude_radps = 0.01;
  in.bdotRateValid = true;
  in.bdotRate_B_radps = Vec3(0.01, 0.01, 0.01);
  in.nominalRateValid = true;
  in.nominalRate_B_radps = Vec3(0.001, 0.001, 0.001);
  return in;
}

struct Case {
  std::string name;
  Mode from;
  void (*edit)(ModeInputs&);
  double duration_s;  // inputs held this long
  Mode expected;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> k = {
      // -> Safe from every mode, immediately.
      {"standby_low_battery", Mode::Standby, [](ModeInputs& i) { i.stateOfCharge = 0.1; }, 0.1, Mode::Safe},
      {"detumbling_low_battery", Mode::Detumbling, [](ModeInputs& i) { i.stateOfCharge = 0.1; }, 0.1, Mode::Safe},
      {"nominal_low_battery", Mode::Nominal, [](ModeInputs& i) { i.stateOfCharge = 0.1; }, 0.1, Mode::Safe},
      {"battery_invalid_no_safe", Mode::Nominal, [](ModeInputs& i) { i.stateOfCharge = 0.1; i.batteryUsable = false; }, 1.0, Mode::Nominal},
      // Safe -> Stand-by only above the exit threshold (hysteresis band 0.15..0.25 holds Safe).
      {"safe_in_band_stays", Mode::Safe, [](ModeInputs& i) { i.stateOfCharge = 0.2; }, 10.0, Mode::Safe},
      {"safe_recovers", Mode::Safe, [](ModeInputs& i) { i.stateOfCharge = 0.3; }, 0.1, Mode::Standby},
      {"safe_ignores_obc", Mode::Safe, [](ModeInputs& i) { i.stateOfCharge = 0.2; i.request = ModeRequest::Detumbling; }, 1.0, Mode::Safe},
      // Stand-by -> Detumbling on OBC command or |omega| > 2.72 rad/s (with dwell), if no detumbling fault.
      {"standby_obc_detumble", Mode::Standby, [](ModeInputs& i) { i.request = ModeRequest::Detumbling; }, 0.1, Mode::Detumbling},
      {"standby_obc_nominal_goes_detumble", Mode::Standby, [](ModeInputs& i) { i.request = ModeRequest::Nominal; }, 0.1, Mode::Detumbling},
      {"standby_obc_detumble_fault", Mode::Standby, [](ModeInputs& i) { i.request = ModeRequest::Detumbling; i.detumbleDiagnosticsOk = false; }, 1.0, Mode::Standby},
      {"standby_high_rate", Mode::Standby, [](ModeInputs& i) { i.rateMagnitude_radps = 3.0; }, 1.1, Mode::Detumbling},
      {"standby_high_rate_short", Mode::Standby, [](ModeInputs& i) { i.rateMagnitude_radps = 3.0; }, 0.5, Mode::Standby},
      {"standby_rate_below", Mode::Standby, [](ModeInputs& i) { i.rateMagnitude_radps = 2.7; }, 10.0, Mode::Standby},
      {"standby_high_rate_fault", Mode::Standby, [](ModeInputs& i) { i.rateMagnitude_radps = 3.0; i.detumbleDiagnosticsOk = false; }, 5.0, Mode::Standby},
      {"standby_stays_quiet", Mode::Standby, [](ModeInputs&) {}, 100.0, Mode::Standby},
      // Detumbling -> Nominal: every axis below 0.035 for the dwell and diagnostics pass.
      {"detumble_to_nominal", Mode::Detumbling, [](ModeInputs&) {}, 30.1, Mode::Nominal},
      {"detumble_dwell_not_reached", Mode::Detumbling, [](ModeInputs&) {}, 29.0, Mode::Detumbling},
      {"detumble_one_axis_high", Mode::Detumbling, [](ModeInputs& i) { i.bdotRate_B_radps.z() = 0.036; }, 100.0, Mode::Detumbling},
      {"detumble_estimator_not_ready", Mode::Detumbling, [](ModeInputs& i) { i.estimatorReady = false; }, 100.0, Mode::Detumbling},
      {"detumble_spin_along_field_gyro_disagrees", Mode::Detumbling, [](ModeInputs& i) { i.nominalRate_B_radps.x() = 0.5; }, 100.0, Mode::Detumbling},
      {"detumble_gyro_just_below_ok", Mode::Detumbling, [](ModeInputs& i) { i.nominalRate_B_radps.x() = 0.034; }, 30.1, Mode::Nominal},
      {"detumble_gyro_above_035", Mode::Detumbling, [](ModeInputs& i) { i.nominalRate_B_radps.x() = 0.04; }, 100.0, Mode::Detumbling},
      {"detumble_nominal_diag_fail", Mode::Detumbling, [](ModeInputs& i) { i.nominalDiagnosticsOk = false; }, 100.0, Mode::Detumbling},
      {"detumble_obc_nominal_no_shortcut", Mode::Detumbling, [](ModeInputs& i) { i.request = ModeRequest::Nominal; i.bdotRate_B_radps.x() = 0.1; }, 1.0, Mode::Detumbling},
      // Detumbling -> Stand-by: failed diagnostics (with dwell) or OBC.
      {"detumble_diag_fail", Mode::Detumbling, [](ModeInputs& i) { i.detumbleDiagnosticsOk = false; }, 5.1, Mode::Standby},
      {"detumble_diag_fail_short", Mode::Detumbling, [](ModeInputs& i) { i.detumbleDiagnosticsOk = false; i.bdotRate_B_radps.x() = 0.1; }, 4.0, Mode::Detumbling},
      {"detumble_obc_standby", Mode::Detumbling, [](ModeInputs& i) { i.request = ModeRequest::Standby; }, 0.1, Mode::Standby},
      // Nominal -> Detumbling: any axis above 0.087 for the dwell.
      {"nominal_rate_high", Mode::Nominal, [](ModeInputs& i) { i.nominalRate_B_radps.y() = -0.09; }, 2.1, Mode::Detumbling},
      {"nominal_rate_high_short", Mode::Nominal, [](ModeInputs& i) { i.nominalRate_B_radps.y() = -0.09; }, 1.5, Mode::Nominal},
      {"nominal_rate_in_band", Mode::Nominal, [](ModeInputs& i) { i.nominalRate_B_radps = Vec3(0.06, -0.06, 0.06); }, 100.0, Mode::Nominal},
      {"nominal_obc_detumble", Mode::Nominal, [](ModeInputs& i) { i.request = ModeRequest::Detumbling; }, 0.1, Mode::Detumbling},
      {"nominal_obc_standby", Mode::Nominal, [](ModeInputs& i) { i.request = ModeRequest::Standby; }, 0.1, Mode::Standby},
      {"nominal_diag_fail", Mode::Nominal, [](ModeInputs& i) { i.nominalDiagnosticsOk = false; }, 5.1, Mode::Standby},
      {"nominal_diag_fail_short", Mode::Nominal, [](ModeInputs& i) { i.nominalDiagnosticsOk = false; }, 4.0, Mode::Nominal},
      {"nominal_stays", Mode::Nominal, [](ModeInputs&) {}, 1000.0, Mode::Nominal},
      {"nominal_obc_nominal_noop", Mode::Nominal, [](ModeInputs& i) { i.request = ModeRequest::Nominal; }, 1.0, Mode::Nominal},
  };
  return k;
}

}  // namespace

TEST(FlightModes, TableOfTransitions) {
  const ModeParameters p;
  for (const auto& c : cases()) {
    ModeManager m(c.from);
    ModeInputs in = healthy();
    c.edit(in);
    const int cycles = static_cast<int>(std::lround(c.duration_s / in.dt));
    Mode got = c.from;
    for (int k = 0; k < cycles; ++k) {
      got = m.update(in, p);
      if (got != c.from) break;  // first transition only
    }
    EXPECT_EQ(static_cast<int>(got), static_cast<int>(c.expected)) << c.name;
  }
}

TEST(FlightModes, DwellRestartsWhenConditionBreaks) {
  const ModeParameters p;
  ModeManager m(Mode::Detumbling);
  ModeInputs in = healthy();
  for (int k = 0; k < 290; ++k) m.update(in, p);  // 29 s low
  in.bdotRate_B_radps.x() = 0.05;                  // one spike
  m.update(in, p);
  in.bdotRate_B_radps.x() = 0.01;
  for (int k = 0; k < 290; ++k) EXPECT_EQ(m.update(in, p), Mode::Detumbling);
  for (int k = 0; k < 20; ++k) m.update(in, p);
  EXPECT_EQ(m.mode(), Mode::Nominal);
}

TEST(FlightModes, CommissioningSequence) {
  // Stand-by at start, detumble on OBC command, nominal by trigger, back to detumbling on a rate spike.
  const ModeParameters p;
  ModeManager m;  // default Stand-by
  EXPECT_EQ(m.mode(), Mode::Standby);
  ModeInputs in = healthy();
  in.bdotRate_B_radps = Vec3(0.3, 0.2, 0.1);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(m.update(in, p), Mode::Standby);
  in.request = ModeRequest::Detumbling;
  EXPECT_EQ(m.update(in, p), Mode::Detumbling);
  EXPECT_TRUE(m.changed());
  in.request = ModeRequest::None;
  for (int k = 0; k < 100; ++k) EXPECT_EQ(m.update(in, p), Mode::Detumbling);
  EXPECT_FALSE(m.detumbleRateConditionMet());
  in.bdotRate_B_radps = Vec3(0.02, -0.02, 0.02);
  m.update(in, p);
  EXPECT_TRUE(m.detumbleRateConditionMet());
  for (int k = 0; k < 400 && m.mode() == Mode::Detumbling; ++k) m.update(in, p);
  EXPECT_EQ(m.mode(), Mode::Nominal);
  in.nominalRate_B_radps = Vec3(0.0, 0.0, 0.2);
  for (int k = 0; k < 30 && m.mode() == Mode::Nominal; ++k) m.update(in, p);
  EXPECT_EQ(m.mode(), Mode::Detumbling);
  EXPECT_STREQ(modeName(Mode::Nominal), "nominal");
}
