#pragma once
// Pipeline stage "guidance" (docs/flight.md "The cycle as a pipeline"): the profile the OBC last
// commanded, the target attitude for it (guidance.hpp; always computed when the orbit is known, for
// telemetry) and the estimated error of the body relative to the target (eq. 34, eq. 30's omega_BT).
#include "adcs/flight/attitude_determination.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/ephemeris.hpp"
#include "adcs/flight/guidance.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct PointingTarget {
  Profile profile{Profile::Nadir};
  TargetAttitude target{};
  // Body relative to target from the estimate; identity / zero without a target or an estimate.
  Quat q_BT{};
  double attitudeError_rad{0.0};
  Vec3 omega_BT_B_radps{Vec3::Zero()};
};

class GuidanceStage {
 public:
  /// Take this cycle's OBC commands; true when the profile changes (the held target offset changes).
  bool command(const ObcCommands& commands) noexcept;
  PointingTarget update(const EphemerisState& eph, const AttitudeEstimate& estimate, double dt_s,
                        const GuidanceParameters& p) noexcept;
  /// A time jump: the finite-difference target rate restarts.
  void restartDifferences() noexcept { guidance_.reset(); }
  void reset() noexcept {
    guidance_.reset();
    profile_ = ProfileCommand{};
  }

 private:
  Guidance guidance_{};
  ProfileCommand profile_{};  // the profile in force until the OBC commands another
};

}  // namespace adcs::flight
