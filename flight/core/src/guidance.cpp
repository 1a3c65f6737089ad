#include "adcs/flight/guidance.hpp"

#include <algorithm>
#include <cmath>

#include "adcs/astro/frames.hpp"

namespace adcs::flight {

OrbitFrameState jnanamOrbitFrame(const Vec3& r, const Vec3& v) noexcept {
  OrbitFrameState o;
  const Vec3 h = r.cross(v);
  const double rn = r.norm(), hn = h.norm();
  if (!(rn > 1.0) || !(hn > 1e-6) || !r.allFinite() || !v.allFinite()) return o;
  // JNANAM "Orbit Frame": X towards nadir, Z along the velocity (in-plane, normal to r), Y = Z x X.
  const Vec3 x = -r / rn;
  const Vec3 y = h / hn;
  const Vec3 z = x.cross(y);
  Mat3 dcm_OI;
  dcm_OI.row(0) = x.transpose();
  dcm_OI.row(1) = y.transpose();
  dcm_OI.row(2) = z.transpose();
  o.q_OI = fromDcm(dcm_OI);
  o.omega_OI_I_radps = h / (rn * rn);  // two-body orbital rate about the orbit normal (omega_0 of eq. 30)
  o.ok = true;
  return o;
}

Quat pegasusFromJnanamOrbitFrame() noexcept {
  // Rows: the Pegasus frame's axes in the JNANAM orbit frame (X nadir, Y orbit normal, Z along track):
  // x along track = Z, y = z x x = nadir x along track = -orbit normal = -Y, z nadir = X.
  static const Quat q_PO = [] {
    Mat3 dcm;
    dcm << 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0;
    return fromDcm(dcm);
  }();
  return q_PO;
}

Quat nadirAttitude(const Quat& q_OI, NadirFrame frame) noexcept {
  return frame == NadirFrame::Pegasus ? multiply(pegasusFromJnanamOrbitFrame(), q_OI) : q_OI;
}

bool alignedFrame(const Vec3& a_B, const Vec3& los_I, const Vec3& c_B, const Vec3& d_I, Quat& q_TI) noexcept {
  const double nl = los_I.norm();
  if (!(nl > 0.0)) return false;
  const Vec3 l = los_I / nl;
  Vec3 d = d_I - l * l.dot(d_I);
  if (d.norm() < 1e-6) return false;
  d.normalize();
  const Vec3 a = a_B.normalized();
  const Vec3 c = (c_B - a * a.dot(c_B)).normalized();
  Mat3 mB, mI;
  mB.col(0) = a;
  mB.col(1) = c;
  mB.col(2) = a.cross(c);
  mI.col(0) = l;
  mI.col(1) = d;
  mI.col(2) = l.cross(d);
  q_TI = fromDcm(mB * mI.transpose());  // dcm_TI maps l -> a, d -> c
  return true;
}

TargetAttitude Guidance::update(const ProfileCommand& cmd, const EphemerisState& eph, const GuidanceParameters& p,
                                double dt) noexcept {
  TargetAttitude t;
  if (!eph.orbitValid) return t;
  const OrbitFrameState o = jnanamOrbitFrame(eph.r_I_m, eph.v_I_mps);
  if (!o.ok) return t;
  t.q_OI = o.q_OI;
  Profile effective = cmd.profile;
  switch (cmd.profile) {
    case Profile::Nadir:
      t.q_TI = nadirAttitude(o.q_OI, p.nadirFrame);  // N-01: q_desired = [1, 0, 0, 0] relative to O (eq. 29)
      break;
    case Profile::OffNadir: {
      // ADC-6: T = O rotated by pitch about Y_O then roll about Z_O, total angle limited to 25 deg.
      Vec3 phi = (toRotationVector(multiply(fromRotationVector(Vec3(0, 0, cmd.offNadirRoll_rad)),
                                            fromRotationVector(Vec3(0, cmd.offNadirPitch_rad, 0)))));
      const double ang = phi.norm();
      if (ang > p.maxOffNadir_rad && ang > 0.0) phi *= p.maxOffNadir_rad / ang;
      t.q_TI = multiply(conjugate(fromRotationVector(phi)), o.q_OI);
      break;
    }
    case Profile::GroundTarget: {
      // ADC-7 / ADC-4: point -Z_B or +Y_B at the target; keep +Y_B (resp. +Z_B) near the orbit normal
      // (resp. along-track), which is what nadir pointing already has.
      const auto rTgtE = astro::ecefFromGeodetic(
          astro::Geodetic{cmd.targetLatitude_rad, cmd.targetLongitude_rad, cmd.targetAltitude_m});
      bool done = false;
      if (rTgtE) {
        const Vec3 rTgtI = astro::dcmEcefFromTeme(eph.gmst_rad).transpose() * *rTgtE;
        const Vec3 los = rTgtI - eph.r_I_m;
        const bool visible = los.dot(rTgtI) < 0.0;  // the target sees the satellite above its horizon
        if (visible) {
          const Mat3 dcm_IO = toDcm(o.q_OI).transpose();
          const Vec3 normal_I = dcm_IO.col(1), along_I = dcm_IO.col(2);
          if (cmd.pointingAxis == PointingAxis::MinusZ) {
            done = alignedFrame(Vec3(0, 0, -1), los, Vec3(0, 1, 0), normal_I, t.q_TI);
          } else {
            done = alignedFrame(Vec3(0, 1, 0), los, Vec3(0, 0, 1), along_I, t.q_TI);
          }
        }
      }
      if (!done) {
        t.q_TI = o.q_OI;
        t.fellBackToNadir = true;
        effective = Profile::Nadir;
      }
      break;
    }
    case Profile::SunRoll: {
      // ADC-8: roll about Z (along-track) so that the panel normal comes as close to the sun as a
      // rotation about Z allows (the sun's projection on the X-Y plane of O).
      double roll = 0.0;
      if (eph.sunValid) {
        const Vec3 s_O = rotate(o.q_OI, eph.sun_I);
        const Vec3 n = p.sunRollPanelAxis == 0 ? Vec3(1, 0, 0)
                       : p.sunRollPanelAxis == 1 ? Vec3(-1, 0, 0)
                       : p.sunRollPanelAxis == 2 ? Vec3(0, 1, 0)
                                                 : Vec3(0, -1, 0);
        if (std::hypot(s_O.x(), s_O.y()) > 1e-3) roll = std::atan2(s_O.y(), s_O.x()) - std::atan2(n.y(), n.x());
      }
      t.q_TI = multiply(conjugate(fromRotationVector(Vec3(0, 0, roll))), o.q_OI);
      break;
    }
  }
  t.q_TI = normalized(t.q_TI);
  // Rate: analytic omega_0 for nadir (eq. 30); finite difference of q_TI otherwise (falls back to the
  // orbit rate on the first cycle of a profile).
  t.omega_TI_I_radps = o.omega_OI_I_radps;
  if (effective != Profile::Nadir && havePrevious_ && previousProfile_ == effective && dt > 0.0 && dt < 2.0) {
    const Vec3 w_T = -toRotationVector(multiply(t.q_TI, conjugate(previous_q_TI_))) / dt;
    t.omega_TI_I_radps = toDcm(t.q_TI).transpose() * w_T;
  }
  havePrevious_ = true;
  previousProfile_ = effective;
  previous_q_TI_ = t.q_TI;
  t.ok = true;
  return t;
}

}  // namespace adcs::flight
