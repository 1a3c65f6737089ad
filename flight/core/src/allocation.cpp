#include "adcs/flight/allocation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace adcs::flight {

Vec3 projectNormalToField(const Vec3& u, const Vec3& b) noexcept {
  const double n = b.norm();
  if (!(n > 0.0)) return Vec3::Zero();
  const Vec3 e = b / n;
  const Mat3 s = skew(e);
  return s.transpose() * s * u;  // eq. 38 as the seed writes it: skew(b_hat)' * skew(b_hat) * T
}

Vec3 dipoleForTorque(const Vec3& t, const Vec3& b) noexcept {
  const double b2 = b.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  return b.cross(t) / b2;
}

bool clipPerAxis(Vec3& m, const Vec3& max) noexcept {
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    if (m[i] > max[i]) {
      m[i] = max[i];
      clipped = true;
    } else if (m[i] < -max[i]) {
      m[i] = -max[i];
      clipped = true;
    }
  }
  return clipped;
}

bool scaleToLimits(Vec3& m, const Vec3& max) noexcept {
  double k = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(m[i]) > max[i]) k = std::min(k, max[i] / std::abs(m[i]));
  }
  if (k < 1.0) {
    m *= k;
    // Rounding must never leave an axis a hair above its limit.
    for (int i = 0; i < 3; ++i) m[i] = std::clamp(m[i], -max[i], max[i]);
    return true;
  }
  return false;
}

namespace {
// Every limit is positive here (desaturateAlongField returns before otherwise).
double largestRatio(const Vec3& m, const Vec3& max) noexcept { return m.cwiseAbs().cwiseQuotient(max).maxCoeff(); }
}  // namespace

Vec3 desaturateAlongField(const Vec3& m, const Vec3& b, const Vec3& max) noexcept {
  const double n = b.norm();
  if (!(n > 0.0) || !m.allFinite() || !b.allFinite() || (max.array() <= 0.0).any()) return m;
  double bestRatio = largestRatio(m, max);
  if (bestRatio <= 1.0) return m;
  const Vec3 u = b / n;
  const Vec3 p = m - u * u.dot(m);  // the torque-making part
  // f(l) = max_i |p_i + l u_i| / max_i; lines a_i + l c_i with a = p / max, c = u / max.
  const Vec3 a = p.cwiseQuotient(max);
  const Vec3 c = u.cwiseQuotient(max);
  std::array<double, 9> candidates{};
  int k = 0;
  for (int i = 0; i < 3; ++i) {
    candidates[static_cast<std::size_t>(k++)] = c[i] != 0.0 ? -a[i] / c[i] : 0.0;  // |line i| = 0
    for (int j = i + 1; j < 3; ++j) {
      // a_i + l c_i = +-(a_j + l c_j)
      const double dMinus = c[i] - c[j];
      const double dPlus = c[i] + c[j];
      candidates[static_cast<std::size_t>(k++)] = dMinus != 0.0 ? (a[j] - a[i]) / dMinus : 0.0;
      candidates[static_cast<std::size_t>(k++)] = dPlus != 0.0 ? -(a[i] + a[j]) / dPlus : 0.0;
    }
  }
  Vec3 best = m;
  for (double l : candidates) {
    if (!std::isfinite(l)) continue;
    const Vec3 trial = p + l * u;
    const double r = largestRatio(trial, max);
    if (r < bestRatio) {
      bestRatio = r;
      best = trial;
    }
  }
  return best;
}

Vec3 fullDutyDipole(const ActuatorParameters& p) noexcept {
  Vec3 m;
  for (int i = 0; i < 3; ++i) {
    // eq. 87 with the steady on-current of eq. 89 (I = V / R): the average dipole of a PWM duty d is
    // d times this (the coils' L/R time constant is far below the PWM period).
    m[i] = p.coreFactor[i] * p.turns[i] * p.area_m2[i] * p.supplyVoltage_V / p.resistance_Ohm[i];
  }
  return m;
}

// The rating (maxDipole) and the most the duty clamp (|d| <= actuationWindow) can reach, whichever is lower.
Vec3 effectiveDipoleLimit(const ActuatorParameters& p) noexcept {
  return p.maxDipole_Am2.cwiseMin(fullDutyDipole(p) * p.actuationWindow);
}

CoilTelemetry coilTelemetry(const Vec3& m, const ActuatorParameters& p) noexcept {
  CoilTelemetry t;
  for (int i = 0; i < 3; ++i) {
    const double k = p.coreFactor[i] * p.turns[i] * p.area_m2[i];  // eq. 87: m = mu_t N I A
    t.current_A[i] = k > 0.0 ? m[i] / k : 0.0;
    t.voltage_V[i] = t.current_A[i] * p.resistance_Ohm[i];
    t.power_W[i] = std::abs(t.voltage_V[i] * t.current_A[i]);
  }
  return t;
}

PwmCommand pwmFromDipole(const Vec3& m, const ActuatorParameters& p) noexcept {
  PwmCommand c;
  const Vec3 mFull = fullDutyDipole(p);
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    double d = m[i] / mFull[i];
    if (!std::isfinite(d)) d = 0.0;
    d = std::clamp(d, -p.actuationWindow, p.actuationWindow);
    c.dutyFraction[ui] = d;
    c.dutyPermille[ui] = static_cast<std::int16_t>(std::lround(1000.0 * d));
    if (c.dutyPermille[ui] != 0) c.enableMask = static_cast<std::uint8_t>(c.enableMask | (1u << i));
  }
  return c;
}

AllocationResult saturateDipole(const Vec3& m, const ActuatorParameters& p, SaturationMethod method) noexcept {
  AllocationResult r;
  r.dipole_B_Am2 = m;
  const Vec3 lim = effectiveDipoleLimit(p);
  r.saturated = method == SaturationMethod::PerAxisClip ? clipPerAxis(r.dipole_B_Am2, lim)
                                                        : scaleToLimits(r.dipole_B_Am2, lim);
  return r;
}

AllocationResult saturateDipole(const Vec3& m, const ActuatorParameters& p) noexcept {
  return saturateDipole(m, p, p.saturation);
}

AllocationResult allocateTorque(const Vec3& torque, const Vec3& b, const ActuatorParameters& p) noexcept {
  const Vec3 tPerp = projectNormalToField(torque, b);
  Vec3 m = dipoleForTorque(tPerp, b);
  if (p.residualCompensation) m -= p.residualDipole_Am2;  // eq. 86
  AllocationResult r = saturateDipole(m, p);
  r.torqueProjected_B_Nm = tPerp;
  return r;
}

}  // namespace adcs::flight
