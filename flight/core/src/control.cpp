#include "adcs/flight/control.hpp"

namespace adcs::flight {

Quat errorQuaternion(const Quat& q_BI, const Quat& q_TI) noexcept { return multiply(q_TI, conjugate(q_BI)); }

Vec3 pdTorque(const Quat& dq, const Vec3& omega, const Vec3& kp, const Vec3& kd) noexcept {
  const double s = dq.w < 0.0 ? -1.0 : 1.0;  // sign(dq_1): take the short way round
  return -s * kp.cwiseProduct(dq.vec()) - kd.cwiseProduct(omega);
}

Vec3 loveraAstolfiTorque(const Quat& dq, const Vec3& omega, const ControlParameters& p) noexcept {
  const double s = dq.w < 0.0 ? -1.0 : 1.0;
  const double eps = p.laEpsilon;
  return -(eps * eps * p.laKq * s * dq.vec() + eps * p.laKw * p.inertiaDiag_kgm2.cwiseProduct(omega));
}

Vec3 attitudeTorque(const Quat& dq, const Vec3& omega, const ControlParameters& p, bool eclipse) noexcept {
  if (p.law == AttitudeLaw::LoveraAstolfi) return loveraAstolfiTorque(dq, omega, p);
  const double kpScale = eclipse ? p.eclipseKpScale : 1.0;  // "PD Kp gain during eclipse 1.2 Kp"
  const double kdScale = eclipse ? p.eclipseKdScale : 1.0;  // "PD Kd gain during eclipse 2 Kd"
  return pdTorque(dq, omega, kpScale * p.kp_Nm, kdScale * p.kd_Nms);
}

}  // namespace adcs::flight
