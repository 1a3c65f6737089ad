#include "adcs/flight/flight_core.hpp"

#include <cmath>

#include "adcs/astro/igrf.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/tle.hpp"
#include "adcs/flight/allocation.hpp"
#include "adcs/flight/magnetic_lqr.hpp"
#include "adcs/flight/control.hpp"
#include "adcs/flight/detumbling.hpp"
#include "adcs/flight/ephemeris.hpp"
#include "adcs/flight/guidance.hpp"
#include "adcs/flight/gyro_thermal.hpp"
#include "adcs/flight/mekf.hpp"
#include "adcs/flight/mode_manager.hpp"
#include "adcs/flight/residual_dipole.hpp"
#include "adcs/flight/sun_gate.hpp"
#include "adcs/flight/sensor_processing.hpp"
#include "adcs/flight/wahba.hpp"

namespace adcs::flight {

class FlightCoreImpl {
 public:
  FlightCoreImpl(const FlightParameters& p, const astro::IgrfModel& model) noexcept
      : params_(p), ephemeris_(model), modes_(p.mode.startInDetumbling ? Mode::Detumbling : Mode::Standby) {}

  const CycleOutputs& step(const CycleInputs& in) noexcept;
  void resetState() noexcept {
    modes_.reset(params_.mode.startInDetumbling ? Mode::Detumbling : Mode::Standby);
    bdot_.reset();
    bias_.reset();
    mekf_.reset();
    residual_.reset();
    thermal_.reset();
    haveLastTemp_ = false;
    magGap_s_ = 0.0;
    gyroGap_s_ = 0.0;
    haveLastGyro_ = false;
    guidance_.reset();
    lqr_.reset();
    ephemeris_.invalidate();
    haveTime_ = false;
    consecutiveRejects_ = 0;
    consecutiveSunRejects_ = 0;
    profile_ = ProfileCommand{};
    const FaultCounters keep{};
    out_ = CycleOutputs{};
    out_.faults = keep;
  }

  FlightParameters params_;
  OnboardEphemeris ephemeris_;
  CycleOutputs out_{};

 private:
  void runEstimator(const ProcessedSensors& s, const EphemerisState& eph, bool sunForEstimator, bool eclipse,
                    double dt) noexcept;

  ModeManager modes_;
  BdotEstimator bdot_{};
  InitialBiasEstimator bias_{};
  Mekf mekf_{};
  ResidualDipoleEstimator residual_{};
  GyroThermalModel thermal_{};
  double magGap_s_{0.0};
  double gyroGap_s_{0.0};
  Vec3 lastGyro_B_radps_{Vec3::Zero()};
  bool haveLastGyro_{false};
  bool haveLastTemp_{false};
  double lastTemp_K_{0.0};
  double time_s_{0.0};  // timeline seconds of the current cycle (thermal sampling)
  Vec3 residualBias_B_radps_{Vec3::Zero()};  // the MEKF bias the residual filter's rate state was built on
  Guidance guidance_{};
  MagneticLqr lqr_{};
  ProfileCommand profile_{};
  bool haveTime_{false};
  double lastTime_s_{0.0};
  int consecutiveRejects_{0};
  int consecutiveSunRejects_{0};  // sun rejected while the magnetometer was accepted
};

namespace {

// Earth radius of the JNANAM Variables Table (Re), for the albedo irradiance factor (Re / r)^2.
constexpr double kEarthRadiusAlbedo_m = 6371200.0;
bool finiteOutputs(const CycleOutputs& o) noexcept {
  return o.dipoleCommand_B_Am2.allFinite() && o.torqueCommand_B_Nm.allFinite() && isFinite(o.q_BI) &&
         o.omega_BI_B_radps.allFinite();
}
}  // namespace

void FlightCoreImpl::runEstimator(const ProcessedSensors& s, const EphemerisState& eph, bool sunForEstimator,
                                  bool eclipse, double dt) noexcept {
  const auto& e = params_.estimator;
  const bool refsOk = eph.fieldValid && s.magUsable;
  if (!mekf_.initialised()) {
    // Initialisation: Wahba solutions (Algorithm 3) spaced in time, then the bias of eq. 20-23.
    out_.estimatorState = EstimatorState::Collecting;
    // Gaps of up to ~0.35 s (a few lost gyro frames) are bridged with the last sample instead of
    // restarting the eq. 20-23 collection (docs/reliability.md finding 6).
    if (!s.gyroUsable) {
      gyroGap_s_ += dt;
      if (gyroGap_s_ > 0.35 || !haveLastGyro_) {
        bias_.reset();
        return;
      }
      bias_.addGyro(lastGyro_B_radps_, dt);
      return;
    }
    gyroGap_s_ = 0.0;
    lastGyro_B_radps_ = s.omega_B_radps;
    haveLastGyro_ = true;
    bias_.addGyro(s.omega_B_radps, dt);
    const double spacing = 2.0;  // s between solutions: Wahba noise / spacing sets the bias error
    // No Wahba sample from a sun vector with a lit face missing (sun_gate.hpp: the FOV cut biases it).
    const bool sunFit = sunFitForWahba(s.sun.intensity, e.wahbaSunMinIntensity);
    if (!sunFit && sunForEstimator) ++out_.faults.sunWahbaSkips;
    if (refsOk && sunForEstimator && eph.sunValid && sunFit && bias_.wantsSolution(spacing)) {
      const WahbaResult w = solveWahba(s.magField_B_T, eph.magField_I_T, 1.0, s.sun.sun_B, eph.sun_I, 1.0);
      if (w.ok) bias_.addSolution(w.q_BI);
    }
    if (bias_.done(e.wahbaSamples)) {
      // Propagate the last solution to now with the gyro it was collected with.
      mekf_.initialise(bias_.lastSolution(), bias_.bias(), e.initAttitudeSigma_rad, e.initBiasSigma_radps);
      consecutiveRejects_ = 0;
      consecutiveSunRejects_ = 0;
      out_.estimatorState = EstimatorState::Running;
    }
    return;
  }

  const bool pegasus = e.variant == EstimatorVariant::PegasusEkf;
  const Vec3 omegaMeas = s.gyroUsable ? s.omega_B_radps : Vec3(out_.omega_BI_B_radps + mekf_.bias());
  if (pegasus && !sunForEstimator) {
    // Pegasus sec. 3.2 "Earth's shadow": estimator switched off; q_hat = q_OI (the desired attitude of
    // eq. 2.18, so in the nadir frame the guidance flies), bias and P held.
    const OrbitFrameState o = jnanamOrbitFrame(eph.r_I_m, eph.v_I_mps);
    if (o.ok) mekf_.setAttitude(nadirAttitude(o.q_OI, params_.guidance.nadirFrame));
    out_.estimatorState = EstimatorState::Holding;
    return;
  }
  double sigmaV2 = e.gyroArw_radpsPerRtHz * e.gyroArw_radpsPerRtHz;
  double sigmaU2 = e.gyroRrw_radps2PerRtHz * e.gyroRrw_radps2PerRtHz;
  if (pegasus) {
    // Table 4.7 / eq. 3.40a: discrete Q = k_Q diag(sigma_w^2, sigma_beta^2) ~ Qc dt.
    sigmaV2 = e.pegasusKQ * e.pegasusSigmaOmega_radps * e.pegasusSigmaOmega_radps * dt;
    sigmaU2 = e.pegasusKQ * e.pegasusSigmaBeta_radps * e.pegasusSigmaBeta_radps * dt;
  } else if (eclipse) {
    sigmaV2 *= e.eclipseQScale;  // "Q Variance during eclipse"
    sigmaU2 *= e.eclipseQScale;
  }
  // The learned thermal drift of the bias since the last cycle (gyro_thermal.hpp), then Algorithm 4.
  if (s.temperatureUsable) {
    if (haveLastTemp_) mekf_.shiftBias(thermal_.coefficient(e.thermal) * (s.temperature_K - lastTemp_K_));
    lastTemp_K_ = s.temperature_K;
    haveLastTemp_ = true;
  }
  mekf_.propagate(omegaMeas, dt, sigmaV2, sigmaU2, e.discretisation);
  out_.estimatorState = EstimatorState::Running;

  bool rejected = false;
  bool magRejected = false;
  bool sunOnlyRejected = false;
  if (refsOk) {
    double sigma = e.magSigma_rad * (eclipse && !pegasus ? std::sqrt(e.eclipseMagRScale) : 1.0);
    if (pegasus) sigma = std::sqrt(e.pegasusKSigma) * e.pegasusSigmaB_T / s.magField_B_T.norm();
    const UpdateResult r = mekf_.updateVector(s.magField_B_T, eph.magField_I_T, sigma, e.gateChi2);
    if (!r.accepted) {
      ++out_.faults.magGated;
      out_.diagnostics |= kDiagMagGated;
      rejected = true;
      magRejected = true;
    }
  }
  // No model-based sun update while a face is near its FOV edge (sun_gate.hpp): not a rejection.
  const bool sunAtEdge = sunForEstimator && eph.sunValid && e.albedoEnabled && eph.orbitValid &&
                         sunNearFovEdge(rotate(mekf_.attitude(), eph.sun_I), e.cssFovHalfAngle_rad,
                                        fovEdgeMargin_rad(e.sunFovEdgeMargin_rad,
                                                          std::sqrt(std::max(0.0, mekf_.covariance().diagonal().head<3>().maxCoeff()))));
  if (sunAtEdge) ++out_.faults.sunFovEdgeSkips;
  if (sunForEstimator && eph.sunValid && !sunAtEdge) {
    double sigma = pegasus ? std::sqrt(e.pegasusKSigma) * e.pegasusSigmaS : e.sunSigma_rad;
    if (!pegasus && eph.shadow == astro::ShadowState::Penumbra) sigma *= std::sqrt(e.penumbraSunRScale);
    UpdateResult r;
    if (e.albedoEnabled && eph.orbitValid) {
      // Sun model with Earth albedo from nadir (JNANAM "Albedo compensation", eq. 76-81 without noise).
      const Quat& q = mekf_.attitude();
      const Vec3 s_B = rotate(q, eph.sun_I);
      const Vec3 nadir_B = rotate(q, Vec3(-eph.r_I_m.normalized()));
      // Albedo irradiance of a nadir-facing plate: reflectivity x cos(sub-satellite solar zenith) x
      // (Re / r)^2, the Lambertian-sphere far-field factor (JNANAM "Albedo effect"; docs/flight.md).
      const double rN = eph.r_I_m.norm();
      const double earthRatio = kEarthRadiusAlbedo_m / rN;
      const double aEff = e.albedoFactor * std::max(0.0, eph.sun_I.dot(eph.r_I_m / rN)) * earthRatio * earthRatio;
      const double cosFov = std::cos(e.cssFovHalfAngle_rad);
      std::array<double, 6> c{};
      Eigen::Matrix<double, 6, 3> dc = Eigen::Matrix<double, 6, 3>::Zero();
      const auto& normals = photodiodeNormals_B();
      for (std::size_t f = 0; f < 6; ++f) {
        const Vec3& n = normals[f];
        const double cs = n.dot(s_B), cn = n.dot(nadir_B);
        if (cs >= cosFov) {
          c[f] += cs;
          dc.row(static_cast<Eigen::Index>(f)) += s_B.cross(n).transpose();
        }
        if (cn >= cosFov) {
          c[f] += aEff * cn;
          dc.row(static_cast<Eigen::Index>(f)) += aEff * nadir_B.cross(n).transpose();
        }
      }
      const Vec3 u = combineFaces(c, params_.sensor.sunVectorMethod);
      Mat3 du = Mat3::Zero();
      for (int axis = 0; axis < 3; ++axis) {
        const auto ip = static_cast<Eigen::Index>(2 * axis), im = ip + 1;
        if (params_.sensor.sunVectorMethod == SunVectorMethod::OppositeFaceDifference) {
          du.row(axis) = dc.row(ip) - dc.row(im);
        } else {
          du.row(axis) = c[static_cast<std::size_t>(ip)] >= c[static_cast<std::size_t>(im)] ? Eigen::RowVector3d(dc.row(ip))
                                                                                             : Eigen::RowVector3d(-dc.row(im));
        }
      }
      const double un = u.norm();
      if (un > 1e-6) {
        const Vec3 h = u / un;
        Mat36 H = Mat36::Zero();
        H.block<3, 3>(0, 0) = (Mat3::Identity() - h * h.transpose()) / un * du;
        r = mekf_.updateGeneric(s.sun.sun_B, h, H, sigma, e.gateChi2);
      }
    } else {
      r = mekf_.updateVector(s.sun.sun_B, eph.sun_I, sigma, e.gateChi2);
    }
    if (!r.accepted) {
      ++out_.faults.sunGated;
      out_.diagnostics |= kDiagSunGated;
      // A sun rejection with the magnetometer accepted is either the sun model disagreeing for a while
      // (field-of-view edge, albedo: bursts of 50-100 rejections with AKE 0.3 deg, and one reset's Wahba
      // came back 169 deg off) or an attitude wrong by a rotation about b, which the magnetometer cannot
      // see (AKE 170 deg after an eclipse, never reset). So it has its own, longer count: a reset
      // only after estimator.sunRejectResetCount in a row (docs/flight.md).
      if (!refsOk || magRejected) {
        rejected = true;
      } else {
        sunOnlyRejected = true;
      }
    } else {
      consecutiveSunRejects_ = 0;
    }
  }
  // Learn the thermal coefficient only while the sun and the field both hold the bias.
  if (!pegasus && e.thermal.enabled && s.temperatureUsable && sunForEstimator && eph.sunValid && refsOk && !rejected) {
    thermal_.offer(time_s_, s.temperature_K, mekf_.bias(), e.thermal);
  }
  consecutiveRejects_ = rejected ? consecutiveRejects_ + 1 : 0;
  if (sunOnlyRejected) ++consecutiveSunRejects_;
  const int inflateAt = std::max(1, e.divergenceRejectCount / 2);
  // Not on sun-only rejections: inflated, the filter took in the mis-modelled sun vector of a
  // field-of-view-edge burst (jnanam-nominal AKE 0.13 -> 0.46 deg sunlit).
  if (e.rejectInflateSigma_rad > 0.0 && consecutiveRejects_ == inflateAt) {
    mekf_.inflateAttitude(e.rejectInflateSigma_rad);
    ++out_.faults.estimatorInflations;
  }
  if (!mekf_.healthy() || consecutiveRejects_ >= e.divergenceRejectCount ||
      consecutiveSunRejects_ >= e.sunRejectResetCount) {
    consecutiveSunRejects_ = 0;
    // Divergence: back to Wahba.
    mekf_.reset();
    bias_.reset();
    consecutiveRejects_ = 0;
    ++out_.faults.estimatorResets;
    out_.diagnostics |= kDiagEstimatorReset;
    out_.estimatorState = EstimatorState::Collecting;
  }
}

const CycleOutputs& FlightCoreImpl::step(const CycleInputs& in) noexcept {
  const FlightParameters& p = params_;
  out_.diagnostics = 0;
  out_.modeChanged = false;
  ++out_.faults.cycles;

  // Time and dt.
  const double t = timelineSeconds(in.time.epochJdUtcDay, in.time.epochJdUtcFraction) +
                   static_cast<double>(in.time.sinceEpoch_ns) * 1e-9;
  const double jdFraction = in.time.epochJdUtcFraction + static_cast<double>(in.time.sinceEpoch_ns) * 1e-9 / 86400.0;
  double dt = p.actuator.controlPeriod_s;
  bool jump = !haveTime_;
  if (haveTime_) {
    const double d = t - lastTime_s_;
    if (in.commands.timeSet || !(d > 0.0) || d > 5.0 * p.actuator.controlPeriod_s + 1.0) {
      jump = true;
    } else {
      dt = d;
    }
  }
  if (jump && haveTime_) {
    ++out_.faults.timeJumps;
    out_.diagnostics |= kDiagTimeJump;
    bdot_.reset();
    guidance_.reset();
    lqr_.reset();
    ephemeris_.invalidate();
  }
  haveTime_ = true;
  lastTime_s_ = t;
  time_s_ = t;

  if (in.commands.profileValid) {
    if (in.commands.profile.profile != profile_.profile) lqr_.reset();  // the held target offset changes
    profile_ = in.commands.profile;
  }

  // Sensors.
  const ProcessedSensors s = processSensors(in, p.sensor);
  if (s.nanInInputs) {
    ++out_.faults.nanDetected;
    out_.diagnostics |= kDiagNanDetected;
  }
  if (!s.magUsable) { ++out_.faults.magUnusable; out_.diagnostics |= kDiagMagUnusable; }
  if (!s.gyroUsable) { ++out_.faults.gyroUnusable; out_.diagnostics |= kDiagGyroUnusable; }
  if (s.gyroSaturated) { ++out_.faults.gyroSaturated; out_.diagnostics |= kDiagGyroSaturated; }
  if (!s.sunUsable) ++out_.faults.sunUnusable;
  if (!s.gnssUsable) ++out_.faults.gnssUnusable;
  if (s.batteryUsable && in.battery.stateOfCharge < p.mode.safeBatteryEnter) out_.diagnostics |= kDiagBatteryLow;

  const bool safe = modes_.mode() == Mode::Safe;
  // Ephemeris (not in Safe: "both sensors will be off").
  EphemerisState eph = ephemeris_.state();
  if (!safe) {
    eph = ephemeris_.update(in.time.epochJdUtcDay, jdFraction, s.gnssUsable, in.gnss.r_E_m, in.gnss.v_E_mps, p.ephemeris);
    if (eph.error) {
      ++out_.faults.ephemerisErrors;
      out_.diagnostics |= kDiagEphemerisError;
    }
  }
  if (!eph.orbitValid) out_.diagnostics |= kDiagNoOrbit;

  // B-dot estimator (eq. 32, eq. 3).
  // A missing sample does not restart the difference: the gap is bridged (the estimator itself
  // restarts after more than 1 s), so 10 % random frame loss keeps the eq. 3 rate estimate alive
  // (docs/reliability.md finding 6).
  if (!safe && s.magUsable) {
    bdot_.update(s.magField_B_T, dt + magGap_s_, p.detumble.bdotFilterTimeConstant_s, p.detumble.rateFilterTimeConstant_s);
    magGap_s_ = 0.0;
  } else if (!s.magUsable) {
    magGap_s_ += dt;
    if (magGap_s_ > 1.0) bdot_.reset();
  }

  // Sun and eclipse.
  const bool sunVisible = s.sunUsable && s.sun.lit;
  const bool modelEclipse = eph.orbitValid && eph.sunValid && p.ephemeris.useEclipseModel;
  const bool eclipse = modelEclipse ? eph.shadow != astro::ShadowState::Sunlit : !sunVisible;
  const bool sunForEstimator = sunVisible && !(modelEclipse && eph.shadow == astro::ShadowState::Umbra);

  // Mode manager.
  ModeInputs mi;
  mi.dt = dt;
  mi.batteryUsable = s.batteryUsable;
  mi.stateOfCharge = in.battery.stateOfCharge;
  mi.request = in.commands.modeRequest;
  const bool gyroLaw = p.detumble.law == DetumbleLaw::GyroProjected;
  mi.detumbleDiagnosticsOk = s.magUsable && (!gyroLaw || s.gyroUsable);
  mi.nominalDiagnosticsOk = s.magUsable && s.gyroUsable && eph.orbitValid && eph.fieldValid && !s.nanInInputs;
  mi.estimatorReady = mekf_.initialised();
  const Vec3 biasNow = mekf_.initialised() ? mekf_.bias() : Vec3::Zero();
  if (s.gyroUsable) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = (s.omega_B_radps - biasNow).norm();
  } else if (bdot_.ready()) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = bdot_.omega_B().norm();
  } else if (s.gyroSaturated) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = in.gyro.range_radps;  // at least the full scale
  }
  mi.bdotRateValid = bdot_.ready();
  mi.bdotRate_B_radps = bdot_.omega_B();
  mi.nominalRateValid = s.gyroUsable || s.gyroSaturated;
  mi.nominalRate_B_radps = s.gyroSaturated ? Vec3::Constant(in.gyro.range_radps) : Vec3(s.omega_B_radps - biasNow);
  const Mode previous = modes_.mode();
  const Mode mode = modes_.update(mi, p.mode);
  out_.mode = mode;
  out_.modeChanged = mode != previous;
  if (out_.modeChanged) ++out_.faults.modeTransitions;

  // Estimation: in Stand-by and Nominal, and in Detumbling once the rates are low (so that the
  // initial state of the Nominal mode is ready when the trigger fires, JNANAM "Nominal mode").
  const bool estimate = mode == Mode::Standby || mode == Mode::Nominal ||
                        (mode == Mode::Detumbling && modes_.detumbleRateConditionMet());
  if (estimate) {
    runEstimator(s, eph, sunForEstimator, eclipse, dt);
  } else {
    mekf_.reset();
    bias_.reset();
    out_.estimatorState = EstimatorState::Off;
  }
  if (mekf_.initialised()) {
    out_.q_BI = mekf_.attitude();
    out_.gyroBias_B_radps = mekf_.bias();
    out_.omega_BI_B_radps = s.gyroUsable ? mekf_.omegaEstimate(s.omega_B_radps) : out_.omega_BI_B_radps;
    const Mat6& P = mekf_.covariance();
    out_.attitudeSigma_rad = P.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    if (P.diagonal().head<3>().maxCoeff() > 0.05 * 0.05) out_.diagnostics |= kDiagEstimatorNotConverged;
  } else {
    out_.q_BI = Quat::identity();
    out_.gyroBias_B_radps.setZero();
    out_.omega_BI_B_radps = s.gyroUsable ? s.omega_B_radps : (bdot_.ready() ? bdot_.omega_B() : Vec3::Zero());
    out_.attitudeSigma_rad.setZero();
    out_.diagnostics |= kDiagEstimatorNotConverged;
  }

  // Residual dipole (residual_dipole.hpp): the rate filter runs on the gyro with the MEKF bias removed,
  // with the dipole commanded last cycle (still in the coils: out_ holds it until below).
  const ResidualDipoleParameters& rp = p.actuator.residualEstimator;
  if (rp.enabled && !safe && s.magUsable && s.gyroUsable) {
    const Vec3 bias = mekf_.initialised() ? mekf_.bias() : Vec3::Zero();
    // A bias jump (MEKF start or reset) would look like an angular acceleration: restart the rate state.
    if ((bias - residualBias_B_radps_).cwiseAbs().maxCoeff() > 10.0 * rp.gyroSigma_radps) residual_.resetRate();
    residualBias_B_radps_ = bias;
    residual_.update(s.omega_B_radps - bias, s.magField_B_T, out_.dipoleCommand_B_Am2, p.actuator.residualDipole_Am2,
                     p.control.inertiaDiag_kgm2, dt, rp);
  } else if (!s.gyroUsable || !s.magUsable) {
    residual_.resetRate();
  }
  // eq. 86 with the online estimate in place of m_hat (a copy of the actuator set only when it is used).
  ActuatorParameters withEstimate;
  const bool useEstimate = rp.enabled && residual_.initialised();
  if (useEstimate) {
    withEstimate = p.actuator;
    withEstimate.residualDipole_Am2 = residual_.dipole_B();
  }
  const ActuatorParameters& actuator = useEstimate ? withEstimate : p.actuator;
  out_.residualDipoleEstimate_B_Am2 = actuator.residualDipole_Am2;

  // Guidance (always computed when the orbit is known, for telemetry).
  const TargetAttitude target = guidance_.update(profile_, eph, p.guidance, dt);
  out_.profile = profile_.profile;
  out_.q_TI = target.q_TI;
  if (target.ok && mekf_.initialised()) {
    out_.q_BT = conjugate(errorQuaternion(out_.q_BI, target.q_TI));
    out_.attitudeError_rad = rotationAngle(out_.q_BT);
    out_.omega_BT_B_radps = out_.omega_BI_B_radps - rotate(out_.q_BI, target.omega_TI_I);
  } else {
    out_.q_BT = Quat::identity();
    out_.attitudeError_rad = 0.0;
    out_.omega_BT_B_radps.setZero();
  }

  // The LQR's gain tables are computed in the background whenever the orbit and the target are known
  // (not only in Nominal), so that a table is ready when the Nominal trigger fires.
  const bool lqrLaw = p.control.law == AttitudeLaw::MagneticLqr;
  if (lqrLaw && !safe && target.ok) {
    lqr_.advance(in.time.epochJdUtcDay, jdFraction, p.actuator.controlPeriod_s, ephemeris_,
                 multiply(target.q_TI, conjugate(target.q_OI)), p.control, effectiveDipoleLimit(p.actuator));
  }
  out_.faults.lqrSweeps = lqr_.counters().sweepsCompleted;
  out_.faults.lqrPredictionFailures = lqr_.counters().predictionFailures;

  // Control and allocation.
  Vec3 dipole = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  bool saturated = false;
  if (mode == Mode::Detumbling && s.magUsable) {
    Vec3 mRaw = Vec3::Zero();
    if (!gyroLaw && bdot_.ready()) {
      mRaw = bdotDipole(bdot_.bdot_B(), p.detumble.bdotGain_Am2PerTps);  // eq. 31
    } else if (gyroLaw && s.gyroUsable) {
      mRaw = gyroDetumbleDipole(s.omega_B_radps - biasNow, s.magField_B_T, effectiveDipoleLimit(p.actuator),
                                p.detumble.gyroGain_Nms);  // eq. 3.4-3.6
    }
    // eq. 86 in Detumbling too: uncompensated, JNANAM's 0.085 A m^2 residual dipole torques the
    // spacecraft at ~5e-4 rad/s^2, more than B-dot removes near the Nominal trigger (docs/flight.md).
    if (actuator.residualCompensation) mRaw -= actuator.residualDipole_Am2;
    const AllocationResult a = saturateDipole(mRaw, actuator);  // Algorithm 6 / eq. 83
    dipole = a.dipole_B_Am2;
    saturated = a.saturated;
  } else if (mode == Mode::Nominal && s.magUsable && target.ok && mekf_.initialised()) {
    const Quat dq = errorQuaternion(out_.q_BI, target.q_TI);  // eq. 34
    if (lqrLaw) {
      Vec3 mRaw = Vec3::Zero();
      const bool rateOk = out_.omega_BT_B_radps.norm() <= p.control.lqrRateLimit_radps;
      if (!rateOk) ++out_.faults.lqrRateLimitCycles;
      if (lqr_.ready(t) && rateOk) {
        // Magnetic LQR: the dipole directly (docs/flight.md "Magnetic LQR").
        mRaw = lqr_.dipole_B(t, dq, out_.omega_BT_B_radps);
      } else {
        // No gain table yet (the first sweep takes ~60 s), or a rate above the LQR's limit: damp the
        // rate relative to the target, m = k (omega_BT x b) / |b|^2, torque -k omega_BT normal to b.
        // The PD's Kd is 20 times too weak for this: the 0.01 rad/s of jnanam-nominal carried the
        // error from 20 to 116 deg before the first table came.
        if (!lqr_.ready(t)) ++out_.faults.lqrFallbackCycles;
        const double b2 = s.magField_B_T.squaredNorm();
        if (b2 > 0.0) mRaw = p.control.lqrFallbackDamping_Nms * out_.omega_BT_B_radps.cross(s.magField_B_T) / b2;
      }
      // Both: eq. 86 compensation, then eq. 83 scaling (the plan's direction matters more than any one
      // axis; per-axis clipping turned it and lost the 20 deg capture in the prototype).
      if (actuator.residualCompensation) mRaw -= actuator.residualDipole_Am2;
      ActuatorParameters scaled = actuator;
      scaled.saturation = SaturationMethod::DirectionPreserving;
      const AllocationResult a = saturateDipole(mRaw, scaled);
      dipole = a.dipole_B_Am2;
      saturated = a.saturated;
      torque = dipole.cross(s.magField_B_T);
    } else {
      torque = attitudeTorque(dq, out_.omega_BT_B_radps, p.control, eclipse);  // eq. 35 / 3.41
      const AllocationResult a = allocateTorque(torque, s.magField_B_T, actuator);  // eq. 38, 82, 86, Alg. 6
      dipole = a.dipole_B_Am2;
      saturated = a.saturated;
    }
  } else if (mode == Mode::Nominal && actuator.residualCompensation) {
    // No attitude control this cycle (estimator re-initialising, no field or target): eq. 86 alone.
    // Zero would leave JNANAM's 0.085 A m^2 residual dipole free to spin the spacecraft up at
    // ~5e-4 rad/s^2 while Wahba collects (seen after an estimator reset, docs/flight.md).
    const AllocationResult a = saturateDipole(Vec3(-actuator.residualDipole_Am2), actuator);
    dipole = a.dipole_B_Am2;
    saturated = a.saturated;
  }
  out_.torqueCommand_B_Nm = torque;
  out_.dipoleCommand_B_Am2 = dipole;
  if (!finiteOutputs(out_)) {
    ++out_.faults.nanDetected;
    out_.diagnostics |= kDiagNanDetected;
    out_.dipoleCommand_B_Am2.setZero();
    out_.torqueCommand_B_Nm.setZero();
    saturated = false;
    if (!isFinite(out_.q_BI) || !out_.omega_BI_B_radps.allFinite()) {
      mekf_.reset();
      bias_.reset();
      out_.q_BI = Quat::identity();
      out_.omega_BI_B_radps.setZero();
    }
  }
  if (saturated) {
    ++out_.faults.dipoleSaturatedCycles;
    out_.diagnostics |= kDiagDipoleSaturated;
  }
  const PwmCommand pwm = pwmFromDipole(out_.dipoleCommand_B_Am2, p.actuator);
  out_.dutyFraction = pwm.dutyFraction;
  out_.dutyPermille = pwm.dutyPermille;
  out_.enableMask = pwm.enableMask;
  out_.actuationWindow_ns = static_cast<std::int64_t>(std::llround(p.actuator.actuationWindow * p.actuator.controlPeriod_s * 1e9));
  out_.torqueExpected_B_Nm = s.magUsable ? Vec3(out_.dipoleCommand_B_Am2.cross(s.magField_B_T)) : Vec3::Zero();  // eq. 33
  const CoilTelemetry coils = coilTelemetry(out_.dipoleCommand_B_Am2, p.actuator);
  out_.coilCurrent_A = coils.current_A;
  out_.coilPower_W = coils.power_W;

  // Telemetry.
  out_.omegaBdot_B_radps = bdot_.omega_B();
  out_.bdot_B_Tps = bdot_.bdot_B();
  out_.eclipse = eclipse;
  out_.sunVisible = sunVisible;
  out_.sun_B = sunVisible ? s.sun.sun_B : Vec3::Zero();
  out_.magField_B_T = s.magField_B_T;
  out_.r_I_m = eph.r_I_m;
  out_.magFieldRef_I_T = eph.magField_I_T;
  out_.sunRef_I = eph.sun_I;
  std::uint16_t v = 0;
  if (s.magUsable) v |= kSensorMag;
  if (s.gyroUsable) v |= kSensorGyro;
  if (sunForEstimator) v |= kSensorSun;
  if (s.gnssUsable) v |= kSensorGnss;
  if (s.temperatureUsable) v |= kSensorTemperature;
  if (s.batteryUsable) v |= kSensorBattery;
  if (eph.orbitValid) v |= kSensorOrbit;
  out_.sensorValidity = v;
  return out_;
}

// ---- FlightCore ---------------------------------------------------------------------------------

FlightCore::FlightCore(std::unique_ptr<FlightCoreImpl> impl) noexcept : impl_(std::move(impl)) {}
FlightCore::FlightCore(FlightCore&&) noexcept = default;
FlightCore& FlightCore::operator=(FlightCore&&) noexcept = default;
FlightCore::~FlightCore() = default;

tl::expected<FlightCore, ParamError> FlightCore::create(const FlightParameters& params, const astro::IgrfModel* igrf) {
  if (auto ok = validate(params); !ok) return tl::unexpected<ParamError>(ok.error());
  const astro::IgrfModel& model = igrf != nullptr ? *igrf : astro::IgrfModel::builtin();
  auto impl = std::make_unique<FlightCoreImpl>(params, model);
  impl->resetState();
  return FlightCore(std::move(impl));
}

const CycleOutputs& FlightCore::step(const CycleInputs& inputs) noexcept { return impl_->step(inputs); }
const CycleOutputs& FlightCore::outputs() const noexcept { return impl_->out_; }

tl::expected<double, ParamError> FlightCore::getParameter(std::uint16_t id) const noexcept {
  return adcs::flight::getParameter(impl_->params_, id);
}

tl::expected<void, ParamError> FlightCore::setParameter(std::uint16_t id, double value) noexcept {
  FlightParameters candidate = impl_->params_;
  if (auto r = adcs::flight::setParameter(candidate, id, value); !r) return r;
  if (auto r = validate(candidate); !r) return r;
  impl_->params_ = candidate;
  return {};
}

tl::expected<void, ParamError> FlightCore::setParameters(const FlightParameters& params) noexcept {
  if (auto r = validate(params); !r) return r;
  impl_->params_ = params;
  return {};
}

const FlightParameters& FlightCore::parameters() const noexcept { return impl_->params_; }

tl::expected<void, TleError> FlightCore::uploadTle(std::string_view line1, std::string_view line2) {
  const auto tle = astro::parseTle(line1, line2);
  if (!tle) return tl::unexpected<TleError>(TleError{tle.error().field, tle.error().message});
  const auto sgp4 = astro::Sgp4::create(*tle);
  if (!sgp4) return tl::unexpected<TleError>(TleError{sgp4.error().field, sgp4.error().message});
  impl_->ephemeris_.setPropagator(*sgp4);
  return {};
}

bool FlightCore::hasTle() const noexcept { return impl_->ephemeris_.hasPropagator(); }

void FlightCore::reset() noexcept { impl_->resetState(); }

}  // namespace adcs::flight
