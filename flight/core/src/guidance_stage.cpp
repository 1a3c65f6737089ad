#include "adcs/flight/guidance_stage.hpp"

#include "adcs/flight/control.hpp"

namespace adcs::flight {

bool GuidanceStage::command(const ObcCommands& commands) noexcept {
  if (!commands.profileValid) return false;
  const bool changed = commands.profile.profile != profile_.profile;
  profile_ = commands.profile;
  return changed;
}

PointingTarget GuidanceStage::update(const EphemerisState& eph, const AttitudeEstimate& estimate, double dt_s,
                                     const GuidanceParameters& p) noexcept {
  PointingTarget out{profile_.profile, guidance_.update(profile_, eph, p, dt_s)};  // built in place (no copy)
  if (out.target.ok && estimate.initialised) {
    out.q_BT = conjugate(errorQuaternion(estimate.q_BI, out.target.q_TI));
    out.attitudeError_rad = rotationAngle(out.q_BT);
    out.omega_BT_B_radps = estimate.omega_BI_B_radps - rotate(estimate.q_BI, out.target.omega_TI_I_radps);
  }
  return out;
}

}  // namespace adcs::flight
