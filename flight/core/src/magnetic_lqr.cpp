#include "adcs/flight/magnetic_lqr.hpp"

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
                             const ControlParameters& p) noexcept {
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
  R_ = Mat3::Identity() * p.lqrDipoleWeight;
  inertia_ = p.inertiaDiag_kgm2;
  P_ = Q_;  // terminal cost
  nextIndex_ = lqrSweepSteps(p) - 1;
  sweeping_ = true;
}

bool MagneticLqr::sweepStep(const OnboardEphemeris& eph) noexcept {
  const double h = building_.step_s;
  const double offset_s = nextIndex_ * h;
  const auto o = eph.predict(sweepJdDay_, sweepJdFraction_ + offset_s / 86400.0);
  if (!o) return false;
  const OrbitFrameState of = jnanamOrbitFrame(o->r_I_m, o->v_I_mps);
  if (!of.ok) return false;
  const Vec3 b_T = R_TO_ * (toDcm(of.q_OI) * o->magField_I_T);
  const Mat3 bc = -(inertia_.cwiseInverse().asDiagonal() * skew(b_T));
  Eigen::Matrix<double, 6, 3> bd;
  bd.topRows<3>() = 0.5 * h * h * bc;
  bd.bottomRows<3>() = h * bc;
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity();
  a.topRightCorner<3, 3>() = Mat3::Identity() * h;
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
                          const Quat& q_TO, const ControlParameters& p) noexcept {
  const double now = timelineSeconds(day, frac);
  if (pending_.valid && now >= pending_.t0_s) {
    active_ = pending_;
    pending_.valid = false;
  }
  if (active_.valid && now >= active_.t0_s + (kStoredGains - 1) * active_.step_s) active_.valid = false;
  if (!sweeping_ && !pending_.valid) startSweep(day, frac, period, q_TO, p);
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

bool MagneticLqr::ready(double t) const noexcept {
  if (!active_.valid) return false;
  const double k = (t - active_.t0_s) / active_.step_s;
  return k >= 0.0 && k < kStoredGains - 1;
}

LqrGain MagneticLqr::gain(double t) const noexcept {
  if (!ready(t)) return LqrGain::Zero();
  const double k = (t - active_.t0_s) / active_.step_s;
  const int i = static_cast<int>(std::floor(k));
  const double f = k - i;
  const auto& g = active_.gains;
  return (1.0 - f) * g[static_cast<std::size_t>(i)] + f * g[static_cast<std::size_t>(i + 1)];
}

Vec3 MagneticLqr::dipole_B(double t, const Quat& q_TB, const Vec3& omega_BT_B) const noexcept {
  if (!ready(t)) return Vec3::Zero();
  // The error as the rotation vector phi e (the short way round, as eq. 35), not 2 q_v: both agree to
  // first order, but d|phi|/dt = e . omega holds at any angle while d|2 q_v|/dt = q_w e . omega fades
  // out near 180 deg, where the 2 q_v law left the error parked for most of an orbit.
  Eigen::Matrix<double, 6, 1> x;
  x.head<3>() = toRotationVector(positiveScalar(q_TB));
  x.tail<3>() = rotate(q_TB, omega_BT_B);  // ω_BT in T
  const Vec3 m_T = -(gain(t) * x);
  return rotate(conjugate(q_TB), m_T);
}

}  // namespace adcs::flight
