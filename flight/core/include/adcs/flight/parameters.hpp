#pragma once
// Flight parameters: one struct, validated before use (ARCHITECTURE.md "Errors"). Every scalar is
// also reachable by a stable ParamId for the CANopen object dictionary (parameter_table.hpp);
// docs/flight.md lists IDs, names, units, ranges and the seed each default comes from.
#include <array>
#include <cstdint>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/flight/attitude.hpp"
#include "adcs/flight/gyro_thermal.hpp"
#include "adcs/flight/residual_dipole.hpp"

namespace adcs::flight {

enum class DetumbleLaw : int {
  BDot = 0,           // JNANAM eq. 31-32 (m = -K bdot), Algorithm 6
  GyroProjected = 1,  // Pegasus eq. 3.4 with the time-optimal gain of eq. 3.5-3.6
};
enum class AttitudeLaw : int {
  JnanamPd = 0,       // JNANAM eq. 34-35
  LoveraAstolfi = 1,  // Pegasus eq. 3.41, table 4.8 gains
  MagneticLqr = 2,    // time-varying LQR on the predicted field (magnetic_lqr.hpp; our addition, docs/flight.md)
};
enum class SaturationMethod : int {
  PerAxisClip = 0,          // JNANAM Algorithm 6
  DirectionPreserving = 1,  // JNANAM eq. 83 (Forbes-Damaren scaling)
};
enum class EstimatorVariant : int {
  Mekf = 0,        // JNANAM Algorithms 4-5, with the eclipse handling of docs/flight.md
  PegasusEkf = 1,  // Pegasus sec. 3.2: switched off in eclipse, k_Sigma/k_Q tuning (table 4.7)
};
enum class SunVectorMethod : int {
  OppositeFaceDifference = 0,  // JNANAM eq. 81
  MaxIntensity = 1,            // Pegasus eq. 2.38
};
enum class OrbitSource : int {
  GnssElseSgp4 = 0,  // GNSS r/v when valid, otherwise SGP4 on the uploaded TLE
  Sgp4Only = 1,
  GnssOnly = 2,
};
// Which body axes the Nadir profile (N-01) aligns with which orbit directions.
enum class NadirFrame : int {
  Jnanam = 0,   // JNANAM "Orbit Frame": X_B nadir, Y_B orbit normal, Z_B along track
  Pegasus = 1,  // Pegasus sec. 2 orbital frame: x_B along track, z_B nadir, y_B = z x x (eq. 2.18)
};

enum class Discretisation : int {
  VanLoan = 0,     // matrix exponential, JNANAM Algorithm 4 lines 3-7
  FirstOrder = 1,  // Phi = I + F dt, Qd = G Q G^T dt (cheap fallback, for comparison)
};

struct ModeParameters {
  double safeBatteryEnter{0.15};               // state of charge [0..1] below which -> Safe ("Triggers")
  double safeBatteryExit{0.25};                // SoC above which Safe -> Stand-by (hysteresis, docs)
  double standbyToDetumbleRate_radps{2.72};    // |omega| trigger, "Triggers"
  double detumbleToNominalRate_radps{0.035};   // per-axis B-dot rate estimate, "Triggers"
  double nominalToDetumbleRate_radps{0.087};   // any axis, "Triggers"
  double detumbleToNominalDwell_s{30.0};       // condition must hold this long (docs)
  double nominalToDetumbleDwell_s{2.0};
  double diagnosticsFailDwell_s{5.0};
  double standbyToDetumbleDwell_s{1.0};
  bool autoDetumbleFromStandby{true};          // the 2.72 rad/s trigger enabled
  bool startInDetumbling{false};               // false: commissioning sequence (start in Stand-by)
  // Automatic recovery from a diagnostics fallback (mode_manager.hpp; ours, docs/flight.md): at most this
  // many in a row, so an intermittent sensor cannot make the modes oscillate ...
  int autoRecoveryLimit{3};
  // ... and this long of healthy Detumbling/Nominal forgets the count (two detumbling dwells).
  double autoRecoveryForget_s{60.0};
};

struct SensorParameters {
  Vec3 magOffset_T{Vec3::Zero()};            // subtracted from the sensor reading (hard iron)
  Vec3 magScale{Vec3::Ones()};               // multiplied after the offset
  Vec3 magMisalignment_rad{Vec3::Zero()};    // small-angle rotation S -> B
  Vec3 gyroOffset_radps{Vec3::Zero()};
  Vec3 gyroScale{Vec3::Ones()};
  Vec3 gyroMisalignment_rad{Vec3::Zero()};
  Vec3 gyroTempCoeff_radpsPerK{Vec3::Zero()};  // zero-rate offset drift (BMX160 +-0.05 deg/s/K)
  double gyroRefTemperature_K{298.15};
  double magMinNorm_T{5.0e-6};   // plausibility: LEO field is 18..65 uT
  double magMaxNorm_T{1.0e-4};
  double gyroMaxRate_radps{35.0};  // plausibility (BMX160 +-2000 deg/s)
  // A reading at this fraction of the selected full scale counts as saturated even without the node's
  // flag (the last LSBs before the rail: the BMX160 clips there, so the reading is a lower bound).
  double gyroSaturationFraction{0.999};
  // A GNSS fix closer to the Earth's centre than this is implausible (below the surface, 6371 km).
  double gnssMinRadius_m{6.0e6};
  bool useMedian{false};           // median of the samples in a cycle ("Sensor processing algorithms")
  std::array<double, 6> cssScale{1, 1, 1, 1, 1, 1};           // face order +X,-X,+Y,-Y,+Z,-Z
  std::array<double, 6> cssDarkCurrent_A{0, 0, 0, 0, 0, 0};
  double cssFullSunCurrent_A{1.2862e-4};  // one face under normal full sun (I_s, eq. 76): 1361 W/m^2 x 0.27 mm^2 x 0.35 A/W
  double cssSunThreshold{0.3};          // sum of |opposite differences| / I_s below this = no sun
  SunVectorMethod sunVectorMethod{SunVectorMethod::OppositeFaceDifference};
};

struct EphemerisParameters {
  int igrfDegree{10};             // IGRF truncation degree (1..13)
  OrbitSource orbitSource{OrbitSource::GnssElseSgp4};
  double updatePeriod_s{1.0};     // "once every 1 second" (On-board ephemeris, Sampling frequency)
  bool useEclipseModel{true};     // Algorithm 2 as a sanity check on the sun sensor
};

struct DetumbleParameters {
  DetumbleLaw law{DetumbleLaw::BDot};
  double bdotGain_Am2PerTps{1.0e4};       // K of eq. 31: k_opt/|b|^2 (Avanzini-Giulietti), not the seed's 1 (docs)
  double bdotFilterTimeConstant_s{0.3};   // low-pass on eq. 32 for the command; 0 = raw eq. 32
  double rateFilterTimeConstant_s{10.0};  // low-pass on eq. 3 for the trigger
  double gyroGain_Nms{0.0};               // k_b of eq. 3.4; 0 = time-optimal k_b* of eq. 3.6
  // Magnetometer gaps up to this long are bridged by the eq. 32 difference (10 % frame loss keeps the
  // eq. 3 estimate alive, docs/reliability.md finding 6); longer ones restart it (eq. 32 assumes 0.1 s).
  double bdotMaxGap_s{1.0};
};

struct EstimatorParameters {
  EstimatorVariant variant{EstimatorVariant::Mekf};
  Discretisation discretisation{Discretisation::VanLoan};
  double gyroArw_radpsPerRtHz{3.0e-4};   // sigma_v, angle random walk density (2.5x BMX160 0.007 deg/s/rtHz)
  double gyroRrw_radps2PerRtHz{1.0e-6};  // sigma_u, bias random walk density (2x the BMX160 bias stability; the thermal drift is in the thermal states)
  double magSigma_rad{0.015};            // 1-sigma of the measured field direction
  double sunSigma_rad{0.03};             // 1-sigma of the measured sun direction
  double eclipseQScale{1.0};             // "Q Variance during eclipse" (Analyses) as a scale
  double eclipseMagRScale{1.0};          // R_mag scale in eclipse
  double penumbraSunRScale{1.0e5};       // "R Variance during eclipse = 1e5 R" used in penumbra
  double gateChi2{16.27};                // 3-dof chi-square 99.9 % innovation gate
  double initAttitudeSigma_rad{0.1};
  double initBiasSigma_radps{0.01};
  int divergenceRejectCount{50};         // consecutive gated rejections -> reset to Wahba
  // At half that count the attitude covariance is first inflated to this sigma: an honest error the
  // filter had become overconfident about (eclipse exit, ~8 deg after magnetometer-only propagation)
  // is then accepted instead of forcing a Wahba reset, which left the controller without an estimate
  // and once re-initialised 45 deg off from a low sun (docs/flight.md "Magnetic LQR"). 0 disables.
  double rejectInflateSigma_rad{0.25};
  // Sun rejections while the magnetometer is accepted reset the estimator only after this many cycles
  // in a row (30 s): longer than the field-of-view-edge bursts, short against a wrong rotation about b.
  int sunRejectResetCount{300};
  bool albedoEnabled{true};  // model-based sun update: +-60 deg FOV cut and Earth albedo (docs/flight.md)
  double albedoFactor{0.3};              // Earth albedo fraction seen by a nadir-facing diode
  // Photodiode half field of view: a face reads nothing beyond it ("Coarse Sun Sensor" table, +-60 deg).
  // The model-based sun update (albedoEnabled) applies the same cut, so a dark face carries no
  // false cosine into the predicted sun vector (docs/flight.md "Sun measurement model").
  double cssFovHalfAngle_rad{60.0 * 3.14159265358979323846 / 180.0};
  // Sun gates at the field-of-view edge (sun_gate.hpp, issue 14 item 4). No model-based sun update while
  // a face is within this margin (+ 3 sigma of the attitude) of its edge; 0 disables.
  double sunFovEdgeMargin_rad{0.02};
  // Wahba takes a sun sample only at |u| / I_s >= this (a lit face missing lowers it); 0 disables.
  double wahbaSunMinIntensity{0.97};
  GyroThermalParameters thermal{};  // learned zero-rate-offset temperature coefficient (gyro_thermal.hpp)
  int wahbaSamples{5};                   // n of eq. 20-23
  // Seconds between the eq. 20-23 Wahba solutions: the Wahba noise divided by the spacing sets the bias
  // error (at 0.1 s it would be ~0.4 rad/s, docs/flight.md "Attitude determination").
  double wahbaSpacing_s{2.0};
  double wahbaMagWeight{1.0};            // a_i of eq. 19 for the field and the sun (equal, Algorithm 3)
  double wahbaSunWeight{1.0};
  // Gyro gaps up to this long (a few lost frames) are bridged with the last sample instead of restarting
  // the eq. 20-23 collection (docs/reliability.md finding 6).
  double gyroGapBridge_s{0.35};
  // Attitude sigma (any axis) above which kDiagEstimatorNotConverged is raised: ~3 deg, twice the
  // 1.66 deg pointing floor of JNANAM table (e), so a converged filter never raises it.
  double convergedSigma_rad{0.05};
  double pegasusKSigma{5.0e3};           // table 4.7
  double pegasusKQ{10.0};                // table 4.7
  double pegasusSigmaOmega_radps{1.0e-3};  // table 4.4
  double pegasusSigmaBeta_radps{21.3e-3};  // table 4.4
  double pegasusSigmaB_T{3.22e-7};         // table 4.4
  double pegasusSigmaS{10.2e-3};           // table 4.4
};

struct ControlParameters {
  AttitudeLaw law{AttitudeLaw::MagneticLqr};  // docs/flight.md "Magnetic LQR": the PD (eq. 35) misses the floors
  // The seed's "Analyses" gains Kp = 1e-5 diag(17,161,139), Kd = 1e-4 diag(152,117,142) keep their
  // axis ratios but are scaled by 3e-5 and 3e-4: the seed values demand 1e3-1e4 times the 0.3 A m^2
  // the coils can give and, projected normal to b, lock the residual rate onto the field line
  // (docs/flight.md "PD gains"). Scaled: bandwidth below the field rotation rate (averaging regime).
  Vec3 kp_Nm{5.1e-9, 4.83e-8, 4.17e-8};   // = 3e-5 * 1e-5 * (17, 161, 139)  [N m]
  Vec3 kd_Nms{4.56e-6, 3.51e-6, 4.26e-6};  // = 3e-4 * 1e-4 * (152, 117, 142)  [N m s]
  double eclipseKpScale{1.2};  // "PD Kp gain during eclipse 1.2 Kp"
  double eclipseKdScale{2.0};  // "PD Kd gain during eclipse 2 Kd"
  double laEpsilon{1.0e-5};    // Pegasus table 4.8
  double laKq{100.0};
  double laKw{250.0};
  Vec3 inertiaDiag_kgm2{2.2e-3, 2.2e-3, 2.2e-3};  // J_B for eq. 3.41 and the LQR model (1.3 kg 1U, docs)
  // Magnetic LQR (docs/flight.md "Magnetic LQR"): cost x'Qx + m'Rm per grid step, Q = diag(qθ I, qω I),
  // R = r I; Bryson-like: 0.3 rad, 3e-3 rad/s and 0.1 A m^2 weigh about alike. Chosen in the prototype
  // sweep recorded there (20 deg / 0.01 rad/s start, eq. 63 disturbance).
  double lqrAttitudeWeight{10.0};   // 1/rad^2
  double lqrRateWeight{1.0e5};      // 1/(rad/s)^2
  double lqrDipoleWeight{100.0};    // 1/(A m^2)^2
  double lqrHorizon_s{5670.0};      // one orbit: shorter horizons with terminal cost Q lost the along-b error
  double lqrGridStep_s{5.0};        // s between gains
  int lqrStepsPerCycle{2};          // Riccati steps per control cycle (cycle cost ~1.5 us each)
  double lqrFallbackDamping_Nms{1.0e-4};  // rate damping until the first table: J/k ~ 22 s
  // Above this |omega_BT| the rate damping takes over from the LQR: saturated, the LQR spun the
  // spacecraft up to 0.06 rad/s capturing from 20 deg + 0.01 rad/s (docs/flight.md "Magnetic LQR").
  double lqrRateLimit_radps{0.015};
  // Rate damping while |omega_BT| is above the limit (after the first table). Strong damping locks a
  // spin onto the field line (the B-dot trap: the part along b is undamped and b drags it along), which
  // held 0.02 rad/s for 7500 s in jnanam-commissioning campaigns at 1e-4. The default is the B-dot
  // optimum of docs/flight.md "B-dot gain" as a torque gain, 2 w0 (1 + sin xi) J_min = 2 x 1.108e-3 x
  // 1.99 x 2.17e-3 ~ 1e-5 N m s (Avanzini & Giulietti); docs/flight.md "Magnetic LQR".
  double lqrRateLimitDamping_Nms{1.0e-5};
  // The LQR's model with the gravity gradient and the orbit-rate (Euler) coupling of the rotating
  // target frame; off: the double integrator. Pegasus (J = diag(2.7, 8.3, 8.3) e-3) needs it, its
  // pitch is unstable (pegasus-tipoff sets it). For the near-cube JNANAM only the orbit-rate coupling is
  // left; it keeps captures from large errors from coming back out and meets issue 14's jnanam-nominal
  // floors over 20 runs (docs/flight.md "Capture from large errors"). On for both spacecraft since
  // session 7, once the residual-dipole filter bridged lost frames (it had made the issue-8 10 % loss
  // clause fail with this model: 0.69 -> 2.26 deg).
  bool lqrOrbitDynamics{true};
  // Pointing gate (issue 14 item 3, docs/flight.md "Pointing gate"): in Nominal the attitude law runs
  // only while the estimator is converged: MEKF initialised, every attitude sigma at most
  // estimator.convergedSigma and every gyro-bias sigma at most this. Until then: rate damping
  // (lqrRateLimitDamping) and eq. 86. 0 switches the bias condition off.
  double pointingGateBiasSigma_radps{2.0e-4};
  // Time constant of the LQR's rate filter (rate_filter.hpp, docs/flight.md "LQR rate filter"): a
  // complementary filter on omega_BT with the commanded torque as feed-forward. 0: the gyro rate as
  // measured (before session 8).
  double lqrRateFilterTime_s{0.0};
};

struct ActuatorParameters {
  Vec3 maxDipole_Am2{0.3, 0.3, 0.33};          // Variables Table "Maximum magnetic dipole"
  SaturationMethod saturation{SaturationMethod::PerAxisClip};
  Vec3 residualDipole_Am2{0.048, 0.051, 0.047};  // m_hat of eq. 86
  bool residualCompensation{true};
  Vec3 turns{700.0, 700.0, 325.0};               // N_coils
  Vec3 area_m2{0.000151, 0.000151, 0.0085};      // A_coils (the table says mm^2; values are m^2)
  Vec3 resistance_Ohm{2.7, 2.7, 12.9};           // R_coils
  Vec3 coreFactor{2.6944, 2.6944, 1.0};          // mu_t = 0.3 (60/13.89)^1.5 for rods, 1 air coil
  double actuationWindow{0.8};                   // fraction of the period the coils may be on
  double controlPeriod_s{0.1};                   // nominal cycle (10 Hz)
  // Coil drive voltage: a duty of 1 drives I = V / R (eq. 89), so the dipole at full duty is
  // mu_t N A V / R (eq. 87). The duty law divides by that, not by maxDipole: JNANAM's coils reach
  // 0.348 / 0.348 / 0.707 A m^2 at full duty, above the 0.3 / 0.3 / 0.33 A m^2 rating (docs/flight.md).
  double supplyVoltage_V{3.3};
  // Before the LQR's dipole is scaled to the limits (eq. 83), its component along b (no torque) is
  // chosen so that the largest |m_i| / max_i is least (allocation.hpp desaturateAlongField). Changes
  // nothing within the limits. Why: Pegasus's 0.04 A m^2 x coil saturated and eq. 83 then scaled the
  // y and z dipoles with it (docs/flight.md "Saturation along b"). Off by default: on JNANAM it changed
  // one capture of 20 in jnanam-nominal (0.64 -> 2.12 deg, a different path through a chaotic capture)
  // and nothing else; on pegasus-tipoff it did not stop the one tumble (docs/results.md), so no
  // scenario sets it.
  bool desaturateAlongField{false};
  // Online residual-dipole estimate (residual_dipole.hpp); when enabled it replaces m_hat in eq. 86.
  ResidualDipoleParameters residualEstimator{};
};

struct GuidanceParameters {
  int sunRollPanelAxis{2};          // body face index +X,-X,+Y,-Y (0..3) rolled toward the sun (ADC-8)
  double maxOffNadir_rad{25.0 * 3.14159265358979323846 / 180.0};  // ADC-6
  // The N-01 nadir target's body-axis convention (Pegasus: its long axis x in the flow, docs/flight.md).
  NadirFrame nadirFrame{NadirFrame::Jnanam};
};

// The cycle's time base (cycle_time.hpp).
struct TimeParameters {
  // A step of the mission time longer than maxGapPeriods control periods plus maxGapMargin_s (or not
  // positive) is a jump: the differences (B-dot, guidance rate, LQR plan) restart and it is counted.
  // 5 periods + 1 s: a few lost SYNCs are bridged, a clock set by the OBC is not.
  double maxGapPeriods{5.0};
  double maxGapMargin_s{1.0};
};

struct FlightParameters {
  ModeParameters mode;
  SensorParameters sensor;
  EphemerisParameters ephemeris;
  DetumbleParameters detumble;
  EstimatorParameters estimator;
  ControlParameters control;
  ActuatorParameters actuator;
  GuidanceParameters guidance;
  TimeParameters time;
};

enum class ParamErrorCode {
  UnknownId,      // no parameter with this ID / name
  OutOfRange,     // value outside [min, max] of its table entry
  NotFinite,      // NaN or infinity
  NotInteger,     // an integer/enum/bool parameter given a fractional value
  Inconsistent,   // cross-field rule broken (e.g. exit threshold below enter threshold)
};

struct ParamError {
  ParamErrorCode code{ParamErrorCode::OutOfRange};
  std::uint16_t id{0};        // the parameter ID (0 when unknown)
  std::string_view field{};   // stable parameter name, e.g. "mode.safeBatteryExit" (static storage)
  double value{0.0};
  double min{0.0};
  double max{0.0};
};

const char* paramErrorCodeName(ParamErrorCode code) noexcept;

/// Validate every field (ranges from the parameter table plus cross-field rules).
tl::expected<void, ParamError> validate(const FlightParameters& p) noexcept;

}  // namespace adcs::flight
