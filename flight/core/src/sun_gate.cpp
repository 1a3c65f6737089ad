#include "adcs/flight/sun_gate.hpp"

#include <algorithm>
#include <cmath>

#include "adcs/flight/sensor_processing.hpp"

namespace adcs::flight {

bool sunNearFovEdge(const Vec3& s_B, double fovHalfAngle_rad, double margin_rad) noexcept {
  if (!(margin_rad > 0.0) || !s_B.allFinite()) return false;
  const double n = s_B.norm();
  if (!(n > 0.0)) return false;
  for (const Vec3& face : photodiodeNormals_B()) {
    const double angle = std::acos(std::clamp(face.dot(s_B) / n, -1.0, 1.0));
    if (std::abs(angle - fovHalfAngle_rad) < margin_rad) return true;
  }
  return false;
}

double fovEdgeMargin_rad(double fixedMargin_rad, double attitudeSigmaMax_rad) noexcept {
  if (!(fixedMargin_rad > 0.0)) return 0.0;
  const double sigma_rad = std::isfinite(attitudeSigmaMax_rad) ? std::max(0.0, attitudeSigmaMax_rad) : 0.0;
  // The 3-sigma term is capped (kMaxFovEdgeSigmaTerm_rad, sun_gate.hpp): uncapped, the gate locked itself out.
  return fixedMargin_rad + std::min(3.0 * sigma_rad, kMaxFovEdgeSigmaTerm_rad);
}

bool sunFitForWahba(double intensity, double minIntensity) noexcept {
  if (!(minIntensity > 0.0)) return true;
  return std::isfinite(intensity) && intensity >= minIntensity;
}

}  // namespace adcs::flight
