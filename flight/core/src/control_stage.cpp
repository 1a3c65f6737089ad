#include "adcs/flight/control_stage.hpp"

#include <cmath>

#include "adcs/flight/control.hpp"
#include "adcs/flight/detumbling.hpp"

namespace adcs::flight {

void ControlStage::reset() noexcept {
  lqr_.reset();
  residual_.reset();
  residualBias_B_radps_.setZero();
  lastDipole_B_Am2_.setZero();
  rateFilter_.reset();
  omegaLqr_BT_B_radps_.setZero();
  pointingGateLatched_ = false;
}

void ControlStage::estimateResidualDipole(const ControlInputs& in, const FlightParameters& p) noexcept {
  // Residual dipole (residual_dipole.hpp): the rate filter runs on the gyro with the MEKF bias removed,
  // with the dipole commanded last cycle (still in the coils).
  const ProcessedSensors& s = in.sensed.sensors;
  const ResidualDipoleParameters& rp = p.actuator.residualEstimator;
  // Nominal only: while detumbling, rates of 0.1-0.5 rad/s make the model's errors (inertia, gyro
  // scale) look like dipoles; on from detumbling, the filter's estimate spun FlightClosedLoop's
  // detumbling back up to 0.19 rad/s at the Nominal trigger.
  if (rp.enabled && !in.safe && in.mode == Mode::Nominal && s.magUsable && s.gyroUsable) {
    const Vec3& bias = in.estimate.gyroBias_B_radps;  // zero while the MEKF is not initialised
    // A bias jump (MEKF start or reset) would look like an angular acceleration: restart the rate state.
    if ((bias - residualBias_B_radps_).cwiseAbs().maxCoeff() > rp.biasJumpSigmas * rp.gyroSigma_radps) {
      residual_.resetRate();
    }
    residualBias_B_radps_ = bias;
    residual_.update(s.omega_B_radps - bias, s.magField_B_T, lastDipole_B_Am2_, p.actuator.residualDipole_Am2,
                     p.control.inertiaDiag_kgm2, in.time.dt_s, rp);
  } else if (rp.enabled && !in.safe && in.mode == Mode::Nominal) {
    // A lost gyro or magnetometer frame: carry the rate state over the gap on the model. Resetting it
    // (before session 7) restarted the filter every ~1 s under 10 % frame loss, and the pointing went
    // from 0.69 to 2.26 deg (FaultsClosedLoop.TenPercentLossOnceConverged..., docs/flight.md).
    residual_.predictOnly(lastDipole_B_Am2_, p.control.inertiaDiag_kgm2, in.time.dt_s, rp);
  } else {
    residual_.resetRate();  // a cycle without an update: the rate state is stale when updates resume
  }
}

void ControlStage::filterLqrRate(const ControlInputs& in, const ActuatorParameters& actuator,
                                 const FlightParameters& p) noexcept {
  const Vec3& measured = in.pointing.omega_BT_B_radps;
  if (!(p.control.lqrRateFilterTime_s > 0.0) || in.safe || in.mode != Mode::Nominal || !in.estimate.initialised ||
      in.estimate.reset) {
    rateFilter_.reset();
    omegaLqr_BT_B_radps_ = measured;
    return;
  }
  // Feed-forward: the torque of the dipole in the coils since the last cycle plus the residual dipole the
  // plant adds to it: the one eq. 86 subtracts (the online estimate or m_hat), or the online estimate
  // alone when eq. 86 is off (the compensation cancels it in the plant, not in the command).
  const ProcessedSensors& s = in.sensed.sensors;
  const bool residualKnown = actuator.residualCompensation || residual_.initialised();
  const Vec3 mResidual = residualKnown ? actuator.residualDipole_Am2 : Vec3::Zero();
  const Vec3 torqueFf = s.magUsable ? Vec3((lastDipole_B_Am2_ + mResidual).cross(s.magField_B_T)) : Vec3::Zero();
  omegaLqr_BT_B_radps_ = rateFilter_.update(measured, s.gyroUsable, torqueFf, p.control.inertiaDiag_kgm2, in.time.dt_s,
                                            p.control.lqrRateFilterTime_s);
}

ActuatorCommand ControlStage::update(const ControlInputs& in, const OnboardEphemeris& ephemeris,
                                     const FlightParameters& p) noexcept {
  ActuatorCommand out;
  estimateResidualDipole(in, p);
  // The pointing gate opens once the estimate has converged after its (re)initialisation and stays
  // open until the estimate is lost or reset: a filter whose sigma about b grows past the bound in an
  // eclipse is still the best attitude there is, and holding the law back then let the error drift
  // (docs/flight.md "Pointing gate").
  if (!in.estimate.initialised || in.estimate.reset) pointingGateLatched_ = false;
  if (!pointingGateLatched_ && pointingGateOpen(in.estimate, p)) pointingGateLatched_ = true;
  // eq. 86 with the online estimate in place of m_hat (a copy of the actuator set only when it is used).
  const bool useEstimate = p.actuator.residualEstimator.enabled && in.mode == Mode::Nominal && residual_.initialised();
  if (useEstimate) {
    withEstimate_ = p.actuator;
    withEstimate_.residualDipole_Am2 = residual_.dipole_B_Am2();
  }
  const ActuatorParameters& actuator = useEstimate ? withEstimate_ : p.actuator;
  out.residualDipoleEstimate_B_Am2 = actuator.residualDipole_Am2;
  out.residualEstimationEnabled = p.actuator.residualEstimator.enabled;
  out.residualEstimateActive = useEstimate;
  if (useEstimate) out.residualDipoleSigma_B_Am2 = residual_.dipoleSigma_B_Am2();
  out.residualRejected = static_cast<std::uint32_t>(residual_.rejected());
  filterLqrRate(in, actuator, p);

  // The LQR's gain tables are computed in the background whenever the orbit and the target are known
  // (not only in Nominal), so that a table is ready when the Nominal trigger fires.
  const TargetAttitude& target = in.pointing.target;
  if (p.control.law == AttitudeLaw::MagneticLqr && !in.safe && target.ok) {
    lqr_.advance(in.time.jdUtcDay, in.time.jdUtcFraction, p.actuator.controlPeriod_s, ephemeris,
                 multiply(target.q_TI, conjugate(target.q_OI)), p.control, effectiveDipoleLimit(p.actuator));
  }
  out.lqr = lqr_.counters();

  const ProcessedSensors& s = in.sensed.sensors;
  if (in.mode == Mode::Detumbling && s.magUsable) {
    detumble(in, actuator, p, out);
  } else if (in.mode == Mode::Nominal && s.magUsable && target.ok && in.estimate.initialised) {
    if (pointingGateLatched_) {
      point(in, actuator, p, out);
    } else {
      out.pointingGated = true;
      dampRate(in, actuator, p.control.lqrRateLimitDamping_Nms, out);
    }
  } else if (in.mode == Mode::Nominal && actuator.residualCompensation) {
    // No attitude control this cycle (estimator re-initialising, no field or target): eq. 86 alone.
    // Zero would leave JNANAM's 0.085 A m^2 residual dipole free to spin the spacecraft up at
    // ~5e-4 rad/s^2 while Wahba collects (seen after an estimator reset, docs/flight.md).
    const AllocationResult a = saturateDipole(Vec3(-actuator.residualDipole_Am2), actuator);
    out.dipole_B_Am2 = a.dipole_B_Am2;
    out.saturated = a.saturated;
  }
  return out;
}

bool pointingGateOpen(const AttitudeEstimate& e, const FlightParameters& p) noexcept {
  // Converged: every attitude sigma within estimator.convergedSigma (the estimate's notConverged), and
  // every bias sigma within control.pointingGateBiasSigma: the LQR turns a rate error dw into ~100 s x dw
  // of pointing error (sqrt(Q_w / Q_theta)), so a bias still settling would be flown as a rate.
  if (!e.initialised || e.notConverged) return false;
  const double gate = p.control.pointingGateBiasSigma_radps;
  return !(gate > 0.0) || e.thermal.biasSigmaMax_radps <= gate;
}

void ControlStage::dampRate(const ControlInputs& in, const ActuatorParameters& actuator, double k_Nms,
                            ActuatorCommand& out) const noexcept {
  // m = k (omega_BT x b) / |b|^2: torque -k omega_BT normal to b, then eq. 86 and eq. 83.
  const ProcessedSensors& s = in.sensed.sensors;
  const double b2 = s.magField_B_T.squaredNorm();
  Vec3 mRaw = Vec3::Zero();
  if (b2 > 0.0) mRaw = k_Nms * in.pointing.omega_BT_B_radps.cross(s.magField_B_T) / b2;
  if (actuator.residualCompensation) mRaw -= actuator.residualDipole_Am2;
  const AllocationResult a = saturateDipole(mRaw, actuator, SaturationMethod::DirectionPreserving);
  out.dipole_B_Am2 = a.dipole_B_Am2;
  out.saturated = a.saturated;
  out.torque_B_Nm = out.dipole_B_Am2.cross(s.magField_B_T);
}

void ControlStage::detumble(const ControlInputs& in, const ActuatorParameters& actuator, const FlightParameters& p,
                            ActuatorCommand& out) const noexcept {
  const ProcessedSensors& s = in.sensed.sensors;
  const bool gyroLaw = p.detumble.law == DetumbleLaw::GyroProjected;
  Vec3 mRaw = Vec3::Zero();
  if (!gyroLaw && in.sensed.bdotReady) {
    mRaw = bdotDipole(in.sensed.bdot_B_Tps, p.detumble.bdotGain_Am2PerTps);  // eq. 31
  } else if (gyroLaw && s.gyroUsable) {
    mRaw = gyroDetumbleDipole(s.omega_B_radps - in.prior.gyroBias_B_radps, s.magField_B_T,
                              effectiveDipoleLimit(p.actuator), p.detumble.gyroGain_Nms);  // eq. 3.4-3.6
  }
  // eq. 86 in Detumbling too: uncompensated, JNANAM's 0.085 A m^2 residual dipole torques the
  // spacecraft at ~5e-4 rad/s^2, more than B-dot removes near the Nominal trigger (docs/flight.md).
  if (actuator.residualCompensation) mRaw -= actuator.residualDipole_Am2;
  const AllocationResult a = saturateDipole(mRaw, actuator);  // Algorithm 6 / eq. 83
  out.dipole_B_Am2 = a.dipole_B_Am2;
  out.saturated = a.saturated;
}

void ControlStage::point(const ControlInputs& in, const ActuatorParameters& actuator, const FlightParameters& p,
                         ActuatorCommand& out) const noexcept {
  const Quat dq = errorQuaternion(in.estimate.q_BI, in.pointing.target.q_TI);  // eq. 34
  if (p.control.law == AttitudeLaw::MagneticLqr) {
    pointLqr(in, dq, actuator, p, out);
    return;
  }
  const ProcessedSensors& s = in.sensed.sensors;
  out.torque_B_Nm = attitudeTorque(dq, in.pointing.omega_BT_B_radps, p.control, in.env.eclipse);  // eq. 35 / 3.41
  const AllocationResult a = allocateTorque(out.torque_B_Nm, s.magField_B_T, actuator);  // eq. 38, 82, 86, Alg. 6
  out.dipole_B_Am2 = a.dipole_B_Am2;
  out.saturated = a.saturated;
}

void ControlStage::pointLqr(const ControlInputs& in, const Quat& dq, const ActuatorParameters& actuator,
                            const FlightParameters& p, ActuatorCommand& out) const noexcept {
  const ProcessedSensors& s = in.sensed.sensors;
  const Vec3& omega_BT = omegaLqr_BT_B_radps_;  // filtered (control.lqrRateFilterTime) or as measured
  const double t = in.time.t_s;
  Vec3 mRaw = Vec3::Zero();
  const bool rateOk = omega_BT.norm() <= p.control.lqrRateLimit_radps;
  out.lqrRateLimited = !rateOk;
  if (lqr_.ready(t) && rateOk) {
    // Magnetic LQR: the dipole directly (docs/flight.md "Magnetic LQR").
    mRaw = lqr_.dipole_B_Am2(t, dq, omega_BT);
  } else {
    // No gain table yet (the first sweep takes ~60 s), or a rate above the LQR's limit: damp the
    // rate relative to the target, m = k (omega_BT x b) / |b|^2, torque -k omega_BT normal to b.
    // The PD's Kd is 20 times too weak for this: the 0.01 rad/s of jnanam-nominal carried the
    // error from 20 to 116 deg before the first table came.
    out.lqrFallback = !lqr_.ready(t);
    const double b2 = s.magField_B_T.squaredNorm();
    const double k_Nms = out.lqrFallback ? p.control.lqrFallbackDamping_Nms : p.control.lqrRateLimitDamping_Nms;
    if (b2 > 0.0) mRaw = k_Nms * omega_BT.cross(s.magField_B_T) / b2;
  }
  // Both: eq. 86 compensation, then eq. 83 scaling (the plan's direction matters more than any one
  // axis; per-axis clipping turned it and lost the 20 deg capture in the prototype).
  if (actuator.residualCompensation) mRaw -= actuator.residualDipole_Am2;
  // Over a limit: first the torque-free component along b (docs/flight.md "Saturation along b").
  if (actuator.desaturateAlongField) mRaw = desaturateAlongField(mRaw, s.magField_B_T, effectiveDipoleLimit(actuator));
  const AllocationResult a = saturateDipole(mRaw, actuator, SaturationMethod::DirectionPreserving);
  out.dipole_B_Am2 = a.dipole_B_Am2;
  out.saturated = a.saturated;
  out.torque_B_Nm = out.dipole_B_Am2.cross(s.magField_B_T);
}

CoilDrive ControlStage::actuate(const Vec3& dipole_B_Am2, const ProcessedSensors& s, const ActuatorParameters& p) noexcept {
  lastDipole_B_Am2_ = dipole_B_Am2;
  CoilDrive d;
  d.pwm = pwmFromDipole(dipole_B_Am2, p);
  d.actuationWindow_ns = static_cast<std::int64_t>(std::llround(p.actuationWindow * p.controlPeriod_s * 1e9));
  d.torqueExpected_B_Nm = s.magUsable ? Vec3(dipole_B_Am2.cross(s.magField_B_T)) : Vec3::Zero();  // eq. 33
  d.coils = coilTelemetry(dipole_B_Am2, p);
  return d;
}

}  // namespace adcs::flight
