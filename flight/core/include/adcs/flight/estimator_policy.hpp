#pragma once
// The attitude filter's tuning policy (estimator.variant): what differs between the JNANAM MEKF and the
// Pegasus EKF, behind one interface, so that attitude_determination.cpp runs one filter sequence.
//   JNANAM (Algorithms 4-5 with docs/flight.md "Eclipse"): Q_c = diag(sigma_v^2, sigma_u^2) from the gyro
//     densities, scaled in eclipse ("Q Variance during eclipse"); R_mag scaled in eclipse; R_sun scaled in
//     penumbra ("R Variance during eclipse = 1e5 R"); learns the gyro's thermal coefficient.
//   Pegasus (sec. 3.2, tables 4.4 / 4.7): Q = k_Q diag(sigma_w^2, sigma_beta^2) per step, Sigma = k_Sigma
//     diag(sigma_b^2, sigma_s^2) (sigma_b / |b| for the unit field vector); in Earth shadow the filter is
//     switched off and q_hat = the nadir attitude (eq. 2.18), bias and P held.
#include "adcs/astro/eclipse.hpp"
#include "adcs/flight/ephemeris.hpp"
#include "adcs/flight/mekf.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

/// What the policies look at in a cycle.
struct FilterConditions {
  bool eclipse{false};          // Environment::eclipse
  bool sunForEstimator{false};  // Environment::sunForEstimator
  astro::ShadowState shadow{astro::ShadowState::Sunlit};
  Vec3 magField_B_T{Vec3::Zero()};  // the calibrated field (Pegasus: sigma_b / |b|)
};

/// Process noise for Mekf::propagate: sigmaV2 [(rad/s)^2/Hz] and sigmaU2 [(rad/s^2)^2/Hz] of Q_c.
struct ProcessNoise {
  double sigmaV2{0.0};
  double sigmaU2{0.0};
};

class EstimatorPolicy {
 public:
  /// True: the filter is switched off this cycle (no propagation, no update); hold() sets the attitude.
  [[nodiscard]] virtual bool filterOff(const FilterConditions& c) const noexcept = 0;
  virtual void hold(Mekf& filter, const EphemerisState& eph, const FlightParameters& p) const noexcept = 0;
  [[nodiscard]] virtual ProcessNoise processNoise(const FilterConditions& c, const EstimatorParameters& e,
                                                  double dt_s) const noexcept = 0;
  /// 1-sigma of the unit field and sun directions [rad].
  [[nodiscard]] virtual double magSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept = 0;
  [[nodiscard]] virtual double sunSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept = 0;
  /// Whether the gyro's thermal coefficient is learned (gyro_thermal.hpp).
  [[nodiscard]] virtual bool learnsThermalBias(const EstimatorParameters& e) const noexcept = 0;

 protected:
  EstimatorPolicy() = default;
  EstimatorPolicy(const EstimatorPolicy&) = default;
  EstimatorPolicy& operator=(const EstimatorPolicy&) = default;
  ~EstimatorPolicy() = default;
};

class JnanamMekfPolicy final : public EstimatorPolicy {
 public:
  [[nodiscard]] bool filterOff(const FilterConditions&) const noexcept override { return false; }
  void hold(Mekf&, const EphemerisState&, const FlightParameters&) const noexcept override {}
  [[nodiscard]] ProcessNoise processNoise(const FilterConditions& c, const EstimatorParameters& e,
                                          double dt_s) const noexcept override;
  [[nodiscard]] double magSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept override;
  [[nodiscard]] double sunSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept override;
  [[nodiscard]] bool learnsThermalBias(const EstimatorParameters& e) const noexcept override { return e.thermal.enabled; }
};

class PegasusEkfPolicy final : public EstimatorPolicy {
 public:
  [[nodiscard]] bool filterOff(const FilterConditions& c) const noexcept override { return !c.sunForEstimator; }
  void hold(Mekf& filter, const EphemerisState& eph, const FlightParameters& p) const noexcept override;
  [[nodiscard]] ProcessNoise processNoise(const FilterConditions& c, const EstimatorParameters& e,
                                          double dt_s) const noexcept override;
  [[nodiscard]] double magSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept override;
  [[nodiscard]] double sunSigma_rad(const FilterConditions& c, const EstimatorParameters& e) const noexcept override;
  [[nodiscard]] bool learnsThermalBias(const EstimatorParameters&) const noexcept override { return false; }
};

/// The policy of a variant (static instances: no allocation).
const EstimatorPolicy& estimatorPolicy(EstimatorVariant variant) noexcept;

}  // namespace adcs::flight
