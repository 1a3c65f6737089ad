#pragma once
// Attitude control laws. JNANAM eq. 34-35 (PD on the error quaternion with the "Analyses" gains and
// their eclipse variants) and Pegasus eq. 3.41 (Lovera-Astolfi), both on the error of the body
// relative to the target frame T.
//
// Error convention (docs/flight.md): dq = q_TB = q_TI (x) conj(q_BI), whose vector part is +sin(phi/2) e
// when the body is rotated by +phi about e from the target; the restoring law is then
// T = -sign(dq_w) Kp dq_v - Kd omega_BT_B_radps (eq. 35), which is what the seed's q_c^-1 (x) q means in
// its own (Markley) product convention.
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

/// Error quaternion q_TB of eq. 34 from q_BI and the target q_TI.
Quat errorQuaternion(const Quat& q_BI, const Quat& q_TI) noexcept;

/// Eq. 35: T = -sign(dq_w) Kp dq_{2:4} - Kd omega.
Vec3 pdTorque(const Quat& q_TB, const Vec3& omega_BT_B_radps, const Vec3& kp_Nm, const Vec3& kd_Nms) noexcept;

/// Eq. 3.41: u = -(eps^2 kq q_{1:3} + eps kw J omega), with the same sign handling as eq. 35.
Vec3 loveraAstolfiTorque(const Quat& q_TB, const Vec3& omega_BT_B_radps, const ControlParameters& p) noexcept;

/// The law selected by the parameters (eclipse gains applied for eq. 35 when `eclipse`).
Vec3 attitudeTorque(const Quat& q_TB, const Vec3& omega_BT_B_radps, const ControlParameters& p, bool eclipse) noexcept;

}  // namespace adcs::flight
