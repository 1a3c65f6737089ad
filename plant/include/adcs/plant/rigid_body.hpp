#pragma once
// Rigid-body attitude dynamics: Euler's rotation equations with the full inertia tensor (Pegasus eq.
// 2.13b, products of inertia included) and quaternion kinematics (Pegasus eq. 2.6, written for q_BI in
// the convention of attitude.hpp), integrated by classical fixed-step RK4 with renormalisation of the
// quaternion after every step (the 7-state system of Pegasus eq. 2.14).
#include <Eigen/Core>
#include <Eigen/LU>

#include "adcs/plant/attitude.hpp"

namespace adcs::plant {

struct RigidState {
  Quat q_BI = quatIdentity();
  Eigen::Vector3d omega_BI_B_radps = Eigen::Vector3d::Zero();
};

class RigidBody {
 public:
  explicit RigidBody(const Eigen::Matrix3d& inertia_B_kgm2) : j_(inertia_B_kgm2), jInv_(inertia_B_kgm2.inverse()) {}
  [[nodiscard]] const Eigen::Matrix3d& inertia() const { return j_; }

  // Pegasus eq. 2.13b: d omega/dt = J^-1 (tau - omega x J omega).
  [[nodiscard]] Eigen::Vector3d omegaDot(const Eigen::Vector3d& omega_BI_B_radps, const Eigen::Vector3d& torque_B_Nm) const {
    return jInv_ * (torque_B_Nm - omega_BI_B_radps.cross(j_ * omega_BI_B_radps));
  }

  [[nodiscard]] double kineticEnergy(const Eigen::Vector3d& omega_BI_B_radps) const {
    return 0.5 * omega_BI_B_radps.dot(j_ * omega_BI_B_radps);
  }
  // Angular momentum in inertial components: H_I = dcm_IB J omega.
  [[nodiscard]] Eigen::Vector3d angularMomentum_I_Nms(const RigidState& s) const {
    return dcmFromQuat(s.q_BI).transpose() * (j_ * s.omega_BI_B_radps);
  }

  // One RK4 step of length dt_s from t_s. torque(t_s, q_BI, omega_BI_B_radps) -> torque_B_Nm [N m] is evaluated at
  // the four RK4 stages (the attitude-dependent torques follow the attitude within the step).
  template <typename TorqueFn>
  [[nodiscard]] RigidState rk4Step(const RigidState& s, double t_s, double dt_s, TorqueFn&& torque) const {
    const auto deriv = [&](double t, const Quat& q, const Eigen::Vector3d& w, Quat& dq, Eigen::Vector3d& dw) {
      dq = quatDerivative(q, w);
      dw = omegaDot(w, torque(t, q, w));
    };
    Quat k1q, k2q, k3q, k4q;
    Eigen::Vector3d k1w, k2w, k3w, k4w;
    const double h = dt_s;
    deriv(t_s, s.q_BI, s.omega_BI_B_radps, k1q, k1w);
    deriv(t_s + 0.5 * h, s.q_BI + 0.5 * h * k1q, s.omega_BI_B_radps + 0.5 * h * k1w, k2q, k2w);
    deriv(t_s + 0.5 * h, s.q_BI + 0.5 * h * k2q, s.omega_BI_B_radps + 0.5 * h * k2w, k3q, k3w);
    deriv(t_s + h, s.q_BI + h * k3q, s.omega_BI_B_radps + h * k3w, k4q, k4w);
    RigidState out;
    out.q_BI = quatNormalized(s.q_BI + (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q));
    out.omega_BI_B_radps = s.omega_BI_B_radps + (h / 6.0) * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    return out;
  }

 private:
  Eigen::Matrix3d j_;
  Eigen::Matrix3d jInv_;
};

}  // namespace adcs::plant
