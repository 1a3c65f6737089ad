#include "adcs/flight/magnetic_lqr.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "adcs/flight/guidance.hpp"

namespace adcs::flight {
namespace {
int stepsPerCycle(const ControlParameters& p) noexcept { return p.lqrStepsPerCycle < 1 ? 1 : p.lqrStepsPerCycle; }
}  // namespace

int lqrSweepSteps(const ControlParameters& p) noexcept {
  return static_cast<int>(std::ceil(p.lqrHorizon_s / p.lqrGridStep_s));
}

double lqrSweepLead_s(const ControlParameters& p, double controlPeriod_s) noexcept {
  return std::ceil(static_cast<double>(lqrSweepSteps(p)) / stepsPerCycle(p)) * controlPeriod_s + p.lqrGridStep_s;
}

void MagneticLqr::reset() noexcept {
  active_.valid = false;
  pending_.valid = false;
  building_.valid = false;
  sweeping_ = false;
}

void MagneticLqr::startSweep(double day, double frac, double period, const Quat& q_TO,
                             const ControlParameters& p, const Vec3& maxDipole_Am2) noexcept {
  const double h = p.lqrGridStep_s;
  const double lead_s = lqrSweepLead_s(p, period);  // the table starts once its sweep has finished
  building_.valid = false;
  building_.step_s = h;
  building_.t0_s = timelineSeconds(day, frac) + lead_s;
  sweepJdDay_ = day;
  sweepJdFraction_ = frac + lead_s / 86400.0;
  R_TO_ = toDcm(q_TO);
  Q_.setZero();
  Q_.topLeftCorner<3, 3>() = Mat3::Identity() * p.lqrAttitudeWeight;
  Q_.bottomRightCorner<3, 3>() = Mat3::Identity() * p.lqrRateWeight;
  // Bryson's rule per axis (inputs normalised by their limits), keeping the mean weight: Pegasus's x
  // coil (0.04 A m^2) is 3.4 times weaker than its y and z (table 4.6); an equal weight planned x
  // dipoles that the eq. 83 scaling then cut, and the whole plan with them (docs/flight.md).
  // A limit of zero (an actuation window of zero) gets a very large finite weight, never 1/0.
  const Vec3 mMax = maxDipole_Am2.cwiseAbs().cwiseMax(1e-6);
  const double mMean = mMax.mean();
  R_ = (mMax.cwiseInverse() * mMean).cwiseAbs2().asDiagonal();
  R_ *= p.lqrDipoleWeight;
  inertia_kgm2_ = p.inertiaDiag_kgm2;
  orbitDynamics_ = p.lqrOrbitDynamics;
  modelReady_ = false;  // the transition matrices are built at the sweep's first step (needs omega_0)
  P_ = Q_;  // terminal cost
  nextIndex_ = lqrSweepSteps(p) - 1;
  sweeping_ = true;
}

Eigen::Matrix<double, 6, 6> lqrErrorDynamics(const Vec3& inertiaDiag_kgm2, const Mat3& R_TO, double orbitRate_radps,
                                             bool orbitDynamics) noexcept {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a.topRightCorner<3, 3>() = Mat3::Identity();
  if (!orbitDynamics) return a;
  const Mat3 j = inertiaDiag_kgm2.asDiagonal();
  const Mat3 jInv = inertiaDiag_kgm2.cwiseInverse().asDiagonal();
  // Nadir and the orbit frame's rate omega_OI in T (JNANAM orbit frame: X nadir, Y orbit normal).
  const Vec3 n = R_TO * Vec3(1.0, 0.0, 0.0);
  const Vec3 w = R_TO * Vec3(0.0, orbitRate_radps, 0.0);
  const Mat3 sn = skew(n);
  const Mat3 sw = skew(w);
  // Gravity gradient 3 w0^2 n x J n (JNANAM eq. 56, Pegasus eq. 2.23) with n_B = n - theta x n, and the
  // Euler terms of omega_BI = omega_BT + R_BT omega_TI with R_BT = I - [theta x], linearised about B = T.
  const double w02 = orbitRate_radps * orbitRate_radps;
  const Mat3 kTheta = 3.0 * w02 * (sn * j * sn - skew(j * n) * sn) + skew(j * w) * sw - sw * j * sw;
  const Mat3 kOmega = skew(j * w) - j * sw - sw * j;
  a.bottomLeftCorner<3, 3>() = jInv * kTheta;
  a.bottomRightCorner<3, 3>() = jInv * kOmega;
  return a;
}

void MagneticLqr::buildModel(double orbitRate_radps) noexcept {
  const Eigen::Matrix<double, 6, 6> a = lqrErrorDynamics(inertia_kgm2_, R_TO_, orbitRate_radps, orbitDynamics_);
  // Zero-order hold over one grid step: Phi = e^{Ah}, Gamma = int_0^h e^{As} ds, by their Taylor
  // series (|A h| <= a few 1e-2 for h <= 60 s at LEO orbit rates: 12 terms are exact to rounding; the
  // double integrator's series ends after two).
  const double h = building_.step_s;
  Eigen::Matrix<double, 6, 6> term = Eigen::Matrix<double, 6, 6>::Identity() * h;  // A^k h^(k+1)/(k+1)!
  phi_ = Eigen::Matrix<double, 6, 6>::Identity();
  gamma_ = term;
  for (int k = 1; k <= 12; ++k) {
    term = (a * term) * (h / (k + 1));
    gamma_ += term;
  }
  phi_ += a * gamma_;  // e^{Ah} = I + A Gamma
  modelReady_ = true;
}

bool MagneticLqr::sweepStep(const OnboardEphemeris& eph) noexcept {
  const double offset_s = nextIndex_ * building_.step_s;
  const auto o = eph.predict(sweepJdDay_, sweepJdFraction_ + offset_s / 86400.0);
  if (!o) return false;
  const OrbitFrameState of = jnanamOrbitFrame(o->r_I_m, o->v_I_mps);
  if (!of.ok) return false;
  if (!modelReady_) buildModel(of.omega_OI_I_radps.norm());
  const Vec3 b_T = R_TO_ * (toDcm(of.q_OI) * o->magField_I_T);
  const Mat3 bc = -(inertia_kgm2_.cwiseInverse().asDiagonal() * skew(b_T));  // omega' = J^-1 (m x b)
  const Eigen::Matrix<double, 6, 3> bd = gamma_.rightCols<3>() * bc;
  const Eigen::Matrix<double, 6, 6>& a = phi_;
  const Eigen::Matrix<double, 3, 6> bdP = bd.transpose() * P_;
  const Mat3 g = R_ + bdP * bd;
  const LqrGain k = g.inverse() * (bdP * a);  // 3x3 inverse: R > 0 keeps g positive definite
  Eigen::Matrix<double, 6, 6> next = Q_ + a.transpose() * P_ * (a - bd * k);
  P_ = 0.5 * (next + next.transpose());
  if (!P_.allFinite() || !k.allFinite()) return false;
  if (nextIndex_ < kStoredGains) building_.gains[static_cast<std::size_t>(nextIndex_)] = k;
  --nextIndex_;
  return true;
}

void MagneticLqr::advance(double day, double frac, double period, const OnboardEphemeris& eph,
                          const Quat& q_TO, const ControlParameters& p, const Vec3& maxDipole_Am2) noexcept {
  const double now = timelineSeconds(day, frac);
  if (pending_.valid && now >= pending_.t0_s) {
    active_ = pending_;
    pending_.valid = false;
  }
  if (active_.valid && now >= active_.t0_s + (kStoredGains - 1) * active_.step_s) active_.valid = false;
  if (!sweeping_ && !pending_.valid) startSweep(day, frac, period, q_TO, p, maxDipole_Am2);
  if (!sweeping_) return;
  for (int i = 0; i < stepsPerCycle(p) && nextIndex_ >= 0; ++i) {
    if (!sweepStep(eph)) {
      ++counters_.predictionFailures;
      sweeping_ = false;  // restarted next cycle
      return;
    }
  }
  if (nextIndex_ < 0) {
    sweeping_ = false;
    building_.valid = true;
    pending_ = building_;
    ++counters_.sweepsCompleted;
    if (now >= pending_.t0_s) {
      active_ = pending_;
      pending_.valid = false;
    }
  }
}

namespace {
// The caller's cycle time and the table start come from the same instant through two roundings (the
// flight core adds the time since epoch in seconds, the sweep in days), so a table swapped in "now"
// could start 1e-7 s after the cycle that asks for it: one fallback cycle every ~37 sweeps (seen in
// pegasus-tipoff). A microsecond of tolerance, with the index clamped to the table.
constexpr double kTableStartTolerance_s = 1e-6;
}  // namespace

bool MagneticLqr::ready(double t) const noexcept {
  if (!active_.valid) return false;
  const double k = (t - active_.t0_s + kTableStartTolerance_s) / active_.step_s;
  return k >= 0.0 && k < kStoredGains - 1;
}

LqrGain MagneticLqr::gain(double t) const noexcept {
  if (!ready(t)) return LqrGain::Zero();
  const double k = std::max(0.0, (t - active_.t0_s) / active_.step_s);
  const int i = static_cast<int>(std::floor(k));
  const double f = k - i;
  const auto& g = active_.gains;
  return (1.0 - f) * g[static_cast<std::size_t>(i)] + f * g[static_cast<std::size_t>(i + 1)];
}

Vec3 MagneticLqr::dipole_B_Am2(double t, const Quat& q_TB, const Vec3& omega_BT_B_radps) const noexcept {
  if (!ready(t)) return Vec3::Zero();
  // The error as the rotation vector phi e (the short way round, as eq. 35), not 2 q_v: both agree to
  // first order, but d|phi|/dt = e . omega holds at any angle while d|2 q_v|/dt = q_w e . omega fades
  // out near 180 deg, where the 2 q_v law left the error parked for most of an orbit.
  Eigen::Matrix<double, 6, 1> x;
  x.head<3>() = toRotationVector(positiveScalar(q_TB));
  x.tail<3>() = rotate(q_TB, omega_BT_B_radps);  // ω_BT in T
  const Vec3 m_T = -(gain(t) * x);
  return rotate(conjugate(q_TB), m_T);
}

}  // namespace adcs::flight
