#include "adcs/flight/estimator_policy.hpp"

#include <cmath>

#include "adcs/flight/guidance.hpp"

namespace adcs::flight {

ProcessNoise JnanamMekfPolicy::processNoise(const FilterConditions& c, const EstimatorParameters& e,
                                            double) const noexcept {
  ProcessNoise q{e.gyroArw_radpsPerRtHz * e.gyroArw_radpsPerRtHz, e.gyroRrw_radps2PerRtHz * e.gyroRrw_radps2PerRtHz};
  if (c.eclipse) {
    q.sigmaV2 *= e.eclipseQScale;  // "Q Variance during eclipse"
    q.sigmaU2 *= e.eclipseQScale;
  }
  return q;
}

double JnanamMekfPolicy::magSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept {
  return e.magSigma_rad * (c.eclipse ? std::sqrt(e.eclipseMagRScale) : 1.0);
}

double JnanamMekfPolicy::sunSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept {
  double sigma = e.sunSigma_rad;
  if (c.shadow == astro::ShadowState::Penumbra) sigma *= std::sqrt(e.penumbraSunRScale);
  return sigma;
}

void PegasusEkfPolicy::hold(Mekf& filter, const EphemerisState& eph, const FlightParameters& p) const noexcept {
  // Pegasus sec. 3.2 "Earth's shadow": estimator switched off; q_hat = q_OI (the desired attitude of
  // eq. 2.18, so in the nadir frame the guidance flies), bias and P held.
  const OrbitFrameState o = jnanamOrbitFrame(eph.r_I_m, eph.v_I_mps);
  if (o.ok) filter.setAttitude(nadirAttitude(o.q_OI, p.guidance.nadirFrame));
}

ProcessNoise PegasusEkfPolicy::processNoise(const FilterConditions&, const EstimatorParameters& e,
                                            double dt_s) const noexcept {
  // Table 4.7 / eq. 3.40a: discrete Q = k_Q diag(sigma_w^2, sigma_beta^2) ~ Qc dt.
  return {e.pegasusKQ * e.pegasusSigmaOmega_radps * e.pegasusSigmaOmega_radps * dt_s,
          e.pegasusKQ * e.pegasusSigmaBeta_radps * e.pegasusSigmaBeta_radps * dt_s};
}

double PegasusEkfPolicy::magSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept {
  return std::sqrt(e.pegasusKSigma) * e.pegasusSigmaB_T / c.magField_B_T.norm();
}

double PegasusEkfPolicy::sunSigma_rad(const FilterConditions&, const EstimatorParameters& e) const noexcept {
  return std::sqrt(e.pegasusKSigma) * e.pegasusSigmaS;
}

const EstimatorPolicy& estimatorPolicy(EstimatorVariant variant) noexcept {
  static const JnanamMekfPolicy kJnanam{};
  static const PegasusEkfPolicy kPegasus{};
  if (variant == EstimatorVariant::PegasusEkf) return kPegasus;
  return kJnanam;
}

}  // namespace adcs::flight
