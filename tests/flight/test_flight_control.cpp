// Control laws: sign conventions pinned by closed-form single-axis cases and a small rigid-body loop.
#include <gtest/gtest.h>

#include "adcs/flight/control.hpp"

using namespace adcs::flight;

TEST(FlightControl, ErrorQuaternionSign) {
  // Body rotated +phi about Z from the target frame: dq = q_TB has vector part +sin(phi/2) z.
  const double phi = 0.2;
  const Quat q_TI = fromRotationVector(Vec3(0.1, -0.3, 0.2));
  const Quat q_BT = conjugate(fromRotationVector(Vec3(0, 0, phi)));  // v_B = R(-phi) v_T
  const Quat q_BI = multiply(q_BT, q_TI);
  const Quat dq = errorQuaternion(q_BI, q_TI);
  EXPECT_NEAR(dq.w, std::cos(phi / 2), 1e-12);
  EXPECT_NEAR(dq.z, std::sin(phi / 2), 1e-12);
  EXPECT_NEAR(dq.x, 0.0, 1e-12);
}

TEST(FlightControl, PdRestoresSingleAxisEq35) {
  const Vec3 kp(17e-5, 161e-5, 139e-5), kd(152e-4, 117e-4, 142e-4);
  const Quat dq = fromRotationVector(Vec3(0, 0, 0.2));  // q_TB for +0.2 rad about Z
  const Vec3 t = pdTorque(dq, Vec3::Zero(), kp, kd);
  EXPECT_NEAR(t.z(), -139e-5 * std::sin(0.1), 1e-15);
  EXPECT_NEAR(t.x(), 0.0, 1e-18);
  // Rate term opposes the rate.
  EXPECT_NEAR(pdTorque(Quat::identity(), Vec3(0.01, 0, 0), kp, kd).x(), -152e-4 * 0.01, 1e-15);
  // sign(dq_1): -q is the same attitude and gives the same torque.
  const Quat neg{-dq.w, -dq.x, -dq.y, -dq.z};
  EXPECT_NEAR(pdTorque(neg, Vec3::Zero(), kp, kd).z(), t.z(), 1e-18);
  // Eclipse gains: 1.2 Kp, 2 Kd.
  ControlParameters p;
  const Vec3 te = attitudeTorque(dq, Vec3(0, 0, 0.01), p, true);
  EXPECT_NEAR(te.z(), -1.2 * p.kp_Nm.z() * std::sin(0.1) - 2.0 * p.kd_Nms.z() * 0.01, 1e-18);
}

TEST(FlightControl, LoveraAstolfiEq341) {
  ControlParameters p;
  p.law = AttitudeLaw::LoveraAstolfi;
  const Quat dq = fromRotationVector(Vec3(0.2, 0, 0));
  const Vec3 w(0.0, 0.01, 0.0);
  const Vec3 u = attitudeTorque(dq, w, p, false);
  EXPECT_NEAR(u.x(), -(1e-10 * 100.0 * std::sin(0.1)), 1e-20);
  EXPECT_NEAR(u.y(), -(1e-5 * 250.0 * 2.2e-3 * 0.01), 1e-18);
}

TEST(FlightControl, RigidBodyLoopConvergesWithFullTorque) {
  // Own truth: rigid body, torque applied directly (no magnetic underactuation), target = inertial
  // frame. A sign error anywhere would diverge instead of converging.
  const Mat3 J = Vec3(2.2e-3, 2.2e-3, 2.2e-3).asDiagonal();
  Quat q_BI = fromRotationVector(Vec3(0.4, -0.3, 0.5));
  Vec3 w = Vec3(0.01, -0.005, 0.008);
  ControlParameters p;
  p.kp_Nm = 1e-5 * Vec3(17, 161, 139);  // the seed's "Analyses" gains: fine with full 3-axis torque
  p.kd_Nms = 1e-4 * Vec3(152, 117, 142);
  const double dt = 0.1;
  for (int k = 0; k < 20000; ++k) {
    const Quat dq = errorQuaternion(q_BI, Quat::identity());
    const Vec3 t = attitudeTorque(dq, w, p, false);
    const Vec3 wdot = J.inverse() * (t - w.cross(J * w));
    w += wdot * dt;
    q_BI = propagate(q_BI, w, dt);
  }
  EXPECT_LT(rotationAngle(q_BI), 1e-3);
  EXPECT_LT(w.norm(), 1e-5);
}
