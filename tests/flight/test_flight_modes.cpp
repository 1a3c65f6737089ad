// Mode manager: table-driven transitions and non-transitions (JNANAM "Triggers", "ADCS mode sequence").
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/flight/mode_manager.hpp"

using namespace adcs::flight;

namespace {

ModeInputs healthy() {
  ModeInputs in;
  in.dt_s = 0.1;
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
    const int cycles = static_cast<int>(std::lround(c.duration_s / in.dt_s));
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

// ------------------------------------------------------------------------------------------------
// Sequences: dwell timers across missing measurements, and the automatic recovery from a diagnostics
// fallback (docs/flight.md "Modes and triggers"). Each phase holds its inputs for its duration; the
// mode at the end of the last phase is checked.
namespace {

struct Phase {
  void (*edit)(ModeInputs&);
  double duration_s;
};
struct SeqCase {
  std::string name;
  Mode from;
  std::vector<Phase> phases;
  Mode expected;
};

// Healthy, but rates above the Nominal trigger: Detumbling stays Detumbling.
void tumbling(ModeInputs& i) { i.bdotRate_B_radps.x() = 0.1; }
void low(ModeInputs&) {}
// The magnetometer frame missing (or invalid): no field, no B-dot rate, both diagnostics fail.
void magMissing(ModeInputs& i) {
  i.detumbleDiagnosticsOk = false;
  i.nominalDiagnosticsOk = false;
  i.bdotRateValid = false;
}
void magMissingTumbling(ModeInputs& i) {
  tumbling(i);
  magMissing(i);
}
void gyroMissing(ModeInputs& i) {
  i.nominalDiagnosticsOk = false;
  i.nominalRateValid = false;
}
void nominalHigh(ModeInputs& i) { i.nominalRate_B_radps.y() = 0.09; }
void standbyHigh(ModeInputs& i) { i.rateMagnitude_radps = 3.0; }
void standbyRateMissing(ModeInputs& i) { i.rateMagnitudeValid = false; }
void obcStandby(ModeInputs& i) { i.request = ModeRequest::Standby; }
void obcDetumble(ModeInputs& i) {
  tumbling(i);
  i.request = ModeRequest::Detumbling;
}
void batteryLow(ModeInputs& i) { i.stateOfCharge = 0.1; }
void batteryBack(ModeInputs& i) { i.stateOfCharge = 0.3; }

const std::vector<SeqCase>& sequences() {
  static const std::vector<SeqCase> k = {
      // Dwell timers: a missing measurement holds the dwell, a measured violation restarts it.
      {"detumble_dwell_holds_over_missing_mag", Mode::Detumbling, {{low, 20.0}, {magMissing, 0.3}, {low, 10.1}}, Mode::Nominal},
      {"detumble_dwell_missing_time_not_counted", Mode::Detumbling, {{low, 20.0}, {magMissing, 4.0}, {low, 9.0}}, Mode::Detumbling},
      {"detumble_dwell_many_gaps", Mode::Detumbling,
       {{low, 10.0}, {magMissing, 0.1}, {low, 10.0}, {magMissing, 0.2}, {low, 10.0}, {magMissing, 0.1}, {low, 0.2}}, Mode::Nominal},
      {"detumble_dwell_restarts_on_measured_high", Mode::Detumbling, {{low, 20.0}, {tumbling, 0.1}, {low, 20.0}}, Mode::Detumbling},
      {"nominal_rate_dwell_holds_over_missing_gyro", Mode::Nominal, {{nominalHigh, 1.5}, {gyroMissing, 0.3}, {nominalHigh, 0.6}}, Mode::Detumbling},
      {"nominal_rate_dwell_restarts_in_band", Mode::Nominal, {{nominalHigh, 1.5}, {low, 0.1}, {nominalHigh, 1.5}}, Mode::Nominal},
      {"standby_rate_dwell_holds_over_missing_rate", Mode::Standby, {{standbyHigh, 0.6}, {standbyRateMissing, 0.3}, {standbyHigh, 0.5}}, Mode::Detumbling},
      // Automatic recovery after a diagnostics fallback: back to Detumbling once healthy for 5 s.
      {"mag_outage_falls_back", Mode::Detumbling, {{tumbling, 10.0}, {magMissingTumbling, 5.1}}, Mode::Standby},
      {"mag_back_recovery_dwell_not_reached", Mode::Detumbling, {{magMissingTumbling, 6.0}, {tumbling, 4.8}}, Mode::Standby},
      {"mag_back_recovers_detumbling", Mode::Detumbling, {{magMissingTumbling, 6.0}, {tumbling, 5.1}}, Mode::Detumbling},
      {"mag_back_recovery_restarts_on_failure", Mode::Detumbling,
       {{magMissingTumbling, 6.0}, {tumbling, 3.0}, {magMissingTumbling, 0.1}, {tumbling, 3.0}}, Mode::Standby},
      {"nominal_mag_outage_recovers_via_detumbling", Mode::Nominal, {{magMissing, 6.0}, {low, 5.1}}, Mode::Detumbling},
      {"nominal_mag_outage_back_in_nominal", Mode::Nominal, {{magMissing, 6.0}, {low, 5.1}, {low, 31.0}}, Mode::Nominal},
      {"nominal_gyro_outage_recovers", Mode::Nominal, {{gyroMissing, 6.0}, {low, 5.1}, {low, 31.0}}, Mode::Nominal},
      // No automatic recovery when Stand-by was the OBC's choice or came from Safe.
      {"obc_standby_stays", Mode::Detumbling, {{magMissingTumbling, 6.0}, {obcStandby, 0.1}, {tumbling, 100.0}}, Mode::Standby},
      {"obc_standby_from_detumbling_stays", Mode::Detumbling, {{obcStandby, 0.1}, {tumbling, 100.0}}, Mode::Standby},
      {"safe_then_standby_stays", Mode::Detumbling, {{batteryLow, 0.1}, {batteryBack, 0.1}, {tumbling, 100.0}}, Mode::Standby},
      {"recovery_needs_detumble_diagnostics", Mode::Detumbling, {{magMissingTumbling, 6.0}, {magMissingTumbling, 100.0}}, Mode::Standby},
      // At most 3 automatic recoveries in a row; an OBC command or 60 s healthy resets the count.
      {"fourth_fallback_stays_standby", Mode::Detumbling,
       {{magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0},
        {magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 100.0}}, Mode::Standby},
      {"third_fallback_still_recovers", Mode::Detumbling,
       {{magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0},
        {magMissingTumbling, 6.0}, {tumbling, 6.0}}, Mode::Detumbling},
      {"obc_command_resets_recovery_count", Mode::Detumbling,
       {{magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0},
        {magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0}, {obcDetumble, 0.1},
        {magMissingTumbling, 6.0}, {tumbling, 6.0}}, Mode::Detumbling},
      {"long_healthy_period_resets_recovery_count", Mode::Detumbling,
       {{magMissingTumbling, 6.0}, {tumbling, 6.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0},
        {magMissingTumbling, 6.0}, {tumbling, 70.0}, {magMissingTumbling, 6.0}, {tumbling, 6.0}}, Mode::Detumbling},
  };
  return k;
}

}  // namespace

TEST(FlightModes, SequencesOfMissingMeasurementsAndRecovery) {
  const ModeParameters p;
  for (const auto& c : sequences()) {
    ModeManager m(c.from);
    for (const auto& ph : c.phases) {
      ModeInputs in = healthy();
      ph.edit(in);
      const int cycles = static_cast<int>(std::lround(ph.duration_s / in.dt_s));
      for (int k = 0; k < cycles; ++k) m.update(in, p);
    }
    EXPECT_EQ(static_cast<int>(m.mode()), static_cast<int>(c.expected)) << c.name;
  }
}

TEST(FlightModes, RecoveryIsReportedAndCounted) {
  const ModeParameters p;
  ModeManager m(Mode::Detumbling);
  ModeInputs in = healthy();
  tumbling(in);
  ModeInputs out = in;
  magMissing(out);
  for (int k = 0; k < 50; ++k) m.update(out, p);  // 5.0 s failed: Stand-by in the 50th cycle
  EXPECT_EQ(m.mode(), Mode::Standby);
  EXPECT_TRUE(m.recoveryPending());
  EXPECT_EQ(m.autoRecoveries(), 0);
  int cycles = 0;
  while (m.mode() == Mode::Standby && cycles < 1000) {
    m.update(in, p);
    ++cycles;
  }
  EXPECT_EQ(cycles, 50);  // healthy for exactly diagnosticsFailDwell (5 s)
  EXPECT_EQ(m.mode(), Mode::Detumbling);
  EXPECT_TRUE(m.changed());
  EXPECT_FALSE(m.recoveryPending());
  EXPECT_EQ(m.autoRecoveries(), 1);
}
