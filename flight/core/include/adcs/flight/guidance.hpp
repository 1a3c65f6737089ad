#pragma once
// Guidance: the commanded attitude q_TI and its rate for the attitude profiles (JNANAM "Attitude
// Profiles" N-01, eq. 29-30; requirements ADC-4, ADC-6, ADC-7, ADC-8). I = TEME.
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/ephemeris.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct OrbitFrameState {
  bool ok{false};
  Quat q_OI{};
  Vec3 omega_OI_I_radps{Vec3::Zero()};
};

/// JNANAM orbit frame (X nadir, Z along-track, Y orbit normal) from an inertial state.
OrbitFrameState jnanamOrbitFrame(const Vec3& r_I_m, const Vec3& v_I_mps) noexcept;

/// q_PO: the Pegasus orbital frame (x along track, z nadir; Pegasus sec. 2) relative to the JNANAM one.
Quat pegasusFromJnanamOrbitFrame() noexcept;

/// The N-01 nadir attitude q_TI for the JNANAM orbit frame q_OI in the convention `frame`
/// (guidance.nadirFrame).
Quat nadirAttitude(const Quat& q_OI, NadirFrame frame) noexcept;

struct TargetAttitude {
  bool ok{false};
  Quat q_TI{};
  Vec3 omega_TI_I_radps{Vec3::Zero()};
  Quat q_OI{};                  // the JNANAM orbit frame the target was built on (the LQR's q_TO)
  bool fellBackToNadir{false};  // ground target below the horizon
};

/// Frame T whose body axis a_B points along los_I and whose axis c_B is as close as possible to d_I.
bool alignedFrame(const Vec3& a_B, const Vec3& los_I, const Vec3& c_B, const Vec3& d_I, Quat& q_TI) noexcept;

class Guidance {
 public:
  void reset() noexcept { havePrevious_ = false; }
  /// Target for this cycle; dt [s] since the previous call (for the rate of non-nadir profiles).
  TargetAttitude update(const ProfileCommand& cmd, const EphemerisState& eph, const GuidanceParameters& p,
                        double dt) noexcept;

 private:
  bool havePrevious_{false};
  Profile previousProfile_{Profile::Nadir};
  Quat previous_q_TI_{};
};

}  // namespace adcs::flight
