#pragma once
// Torque allocation and actuator mapping (JNANAM "Control Torque allocation", "Actuator model",
// eq. 33, 38, 82-90, Algorithm 6) and the PWM command of the ICD.
#include <array>
#include <cstdint>

#include "adcs/flight/attitude.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

/// Eq. 38: the part of u normal to b, skew(b_hat)^T skew(b_hat) u = (I - b_hat b_hat^T) u.
Vec3 projectNormalToField(const Vec3& u_B, const Vec3& b_B_T) noexcept;

/// Eq. 82: m = (b x T) / |b|^2, the smallest dipole whose torque m x b is T's normal part.
Vec3 dipoleForTorque(const Vec3& torque_B_Nm, const Vec3& b_B_T) noexcept;

/// Algorithm 6: clip each axis to [-max_i, max_i]. Returns true when any axis was clipped.
bool clipPerAxis(Vec3& m_Am2, const Vec3& max_Am2) noexcept;

/// Eq. 83: scale the whole vector by k = min_i |max_i / m_i| when any axis exceeds (direction kept).
bool scaleToLimits(Vec3& m_Am2, const Vec3& max_Am2) noexcept;

/// The dipole's component along b makes no torque (m x b). When m exceeds a limit, choose that component
/// to bring the largest ratio |m_i| / max_i as low as it goes, with m x b unchanged: m' = m_perp + l b_hat,
/// l minimising max_i |m_perp,i + l b_hat_i| / max_i (convex, piecewise linear: the minimum is at one of
/// the nine crossings of two of the six lines or at a zero of one). Returns m itself when it is within
/// the limits or b is zero, so an unsaturated command is never changed. The result may still exceed a
/// limit (then eq. 83 or Algorithm 6 follows), but by the least factor any m with the same torque can.
Vec3 desaturateAlongField(const Vec3& m_Am2, const Vec3& b_B_T, const Vec3& max_Am2) noexcept;

struct CoilTelemetry {
  Vec3 current_A{Vec3::Zero()};  // eq. 87-88: I_i = m_i / (mu_t N_i A_i)
  Vec3 voltage_V{Vec3::Zero()};  // eq. 89
  Vec3 power_W{Vec3::Zero()};    // eq. 90 (P = V I, magnitude)
};
CoilTelemetry coilTelemetry(const Vec3& m_Am2, const ActuatorParameters& p) noexcept;

struct PwmCommand {
  std::array<double, 3> dutyFraction{0.0, 0.0, 0.0};
  std::array<std::int16_t, 3> dutyPermille{0, 0, 0};
  std::uint8_t enableMask{0};
};

/// Average-dipole PWM: duty_i = m_i / fullDutyDipole_i, limited to +-actuationWindow (the coils are off
/// for the rest of the period, which contains the magnetometer sampling instant).
PwmCommand pwmFromDipole(const Vec3& m_Am2, const ActuatorParameters& p) noexcept;

/// The dipole limits actually available per axis: min(maxDipole, fullDutyDipole * actuationWindow).
Vec3 effectiveDipoleLimit(const ActuatorParameters& p) noexcept;
/// Average dipole of each coil at duty 1: mu_t N A V / R (eq. 87, 89) [A m^2].
Vec3 fullDutyDipole(const ActuatorParameters& p) noexcept;

struct AllocationResult {
  Vec3 dipole_B_Am2{Vec3::Zero()};
  Vec3 torqueProjected_B_Nm{Vec3::Zero()};  // eq. 38 normal part of the request
  bool saturated{false};
};

/// Nominal-mode chain: project (eq. 38), dipole (eq. 82), residual compensation (eq. 86), then
/// Algorithm 6 or eq. 83 against the effective limits.
AllocationResult allocateTorque(const Vec3& torque_B_Nm, const Vec3& magField_B_T, const ActuatorParameters& p) noexcept;

/// Saturation only (Detumbling: B-dot dipoles go straight to Algorithm 6 / eq. 83).
AllocationResult saturateDipole(const Vec3& m_Am2, const ActuatorParameters& p) noexcept;
/// The same with the method given instead of p.saturation (the LQR always scales, eq. 83).
AllocationResult saturateDipole(const Vec3& m_Am2, const ActuatorParameters& p, SaturationMethod method) noexcept;

}  // namespace adcs::flight
