#include "adcs/plant/environment.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "adcs/astro/eclipse.hpp"
#include "adcs/astro/frames.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/igrf.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/sun.hpp"
#include "adcs/astro/time.hpp"
#include "adcs/astro/tle.hpp"

namespace adcs::plant {

double atmosphereDensity(const EnvironmentConstants& env, double altitude_m) {
  return env.atmosphereDensity0_kg_m3 *
         std::exp(-(altitude_m - env.atmosphereReferenceAltitude_m) / env.atmosphereScaleHeight_m);
}

double albedoFraction(const EnvironmentConstants& env, const Eigen::Vector3d& r_I_m,
                      const Eigen::Vector3d& sunDirFromEarth_I) {
  const double r = r_I_m.norm();
  const double cosZenith = r_I_m.dot(sunDirFromEarth_I) / (r * sunDirFromEarth_I.norm());
  if (!(cosZenith > 0.0)) return 0.0;
  const double ratio = env.earthRadius_m / r;
  return env.albedoReflectivity * cosZenith * ratio * ratio;
}

double circularOrbitPeriod(const CircularOrbit& orbit, double mu, double earthRadius_m) {
  const double rO = earthRadius_m + orbit.altitude_m;
  return 2.0 * 3.14159265358979323846 * std::sqrt(rO * rO * rO / mu);
}

CircularOrbitState circularOrbitAt(const CircularOrbit& orbit, double mu, double earthRadius_m, double t_s) {
  constexpr double kTwoPi = 6.283185307179586;
  const double rO = earthRadius_m + orbit.altitude_m;
  const double period = circularOrbitPeriod(orbit, mu, earthRadius_m);
  const double nuDot = kTwoPi / period;                 // eq. 2.15a
  const double raanDot = kTwoPi / orbit.tropicalYear_s;  // eq. 2.15b
  const double nu = orbit.anomaly0_rad + nuDot * t_s;
  const double raan = orbit.raan0_rad + raanDot * t_s;
  const double ci = std::cos(orbit.inclination_rad), si = std::sin(orbit.inclination_rad);
  const double cn = std::cos(nu), sn = std::sin(nu);
  const double cO = std::cos(raan), sO = std::sin(raan);
  // Columns of R_z(Omega) R_x(i): the node direction and the in-plane normal to it.
  const Eigen::Vector3d p(cO, sO, 0.0);
  const Eigen::Vector3d q(-sO * ci, cO * ci, si);
  CircularOrbitState s;
  s.r_I_m = rO * (cn * p + sn * q);
  const Eigen::Vector3d vPlane = rO * nuDot * (-sn * p + cn * q);
  s.v_I_mps = vPlane + Eigen::Vector3d(0.0, 0.0, raanDot).cross(s.r_I_m);  // node precession term
  return s;
}

tl::expected<double, ConfigError> epochJulianDate(const UtcEpoch& epoch) {
  astro::CalendarTime c;
  c.year = epoch.year;
  c.month = epoch.month;
  c.dayOfMonth = epoch.day;
  c.hour = epoch.hour;
  c.minute = epoch.minute;
  c.second = epoch.second;
  const auto jd = astro::julianDateFromCalendar(c);
  if (!jd) return tl::unexpected(ConfigError{"epoch.utc", jd.error().field + ": " + jd.error().message});
  return jd->total();
}

namespace {

class AstroEphemeris final : public Ephemeris {
 public:
  AstroEphemeris(const PlantConfig& config, astro::JulianDate epochUtc, double decimalYear,
                 std::optional<astro::Sgp4> sgp4, astro::IgrfCoefficients igrf)
      : config_(config), epoch_{epochUtc}, decimalYear0_(decimalYear), sgp4_(std::move(sgp4)),
        igrf_(igrf) {}

  [[nodiscard]] EnvironmentSample at(std::int64_t t_ns) const override {
    EnvironmentSample s;
    const astro::JulianDate jd = astro::julianDateAt(epoch_, t_ns);
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    if (sgp4_) {
      const auto st = sgp4_->propagateTo(jd);
      if (!st) {
        s.ok = false;
        return s;
      }
      s.r_I_m = st->r_I_m;
      s.v_I_mps = st->v_I_mps;
    } else {
      const auto& env = config_.spacecraft.environment;
      const auto st = circularOrbitAt(config_.orbit.circular, env.mu(), env.earthRadius_m, t_s);
      s.r_I_m = st.r_I_m;
      s.v_I_mps = st.v_I_mps;
    }
    const double gmst = astro::gmstRad(astro::ut1FromUtc(jd).total());
    s.dcm_EI = astro::dcmEcefFromTeme(gmst);
    // IGRF coefficients are linear in time inside an epoch interval; the coefficient set of the scenario
    // epoch is used for the whole run (secular variation < 0.5 nT/day, docs/plant.md).
    const auto bE = igrf_.fieldEcef(s.dcm_EI * s.r_I_m);
    if (!bE) {
      s.ok = false;
      return s;
    }
    s.magField_I_T = s.dcm_EI.transpose() * *bE;
    const auto sun = astro::sunPositionMod(astro::ut1FromUtc(jd));
    if (!sun) {
      s.ok = false;
      return s;
    }
    const Eigen::Vector3d rSun_I_m = sun->position_MOD();
    s.sunDir_I = (rSun_I_m - s.r_I_m).normalized();
    if (config_.models.eclipse) {
      const auto sh = astro::shadowConical(s.r_I_m, rSun_I_m);
      if (!sh) {
        s.ok = false;
        return s;
      }
      s.sunFraction = sh->sunFraction;
    }
    return s;
  }

 private:
  PlantConfig config_;
  astro::MissionEpoch epoch_;
  double decimalYear0_;
  std::optional<astro::Sgp4> sgp4_;
  astro::IgrfCoefficients igrf_;
};

}  // namespace

tl::expected<std::shared_ptr<const Ephemeris>, ConfigError> makeAstroEphemeris(const PlantConfig& config) {
  astro::CalendarTime c;
  c.year = config.epoch.year;
  c.month = config.epoch.month;
  c.dayOfMonth = config.epoch.day;
  c.hour = config.epoch.hour;
  c.minute = config.epoch.minute;
  c.second = config.epoch.second;
  const auto jd = astro::julianDateFromCalendar(c);
  if (!jd) return tl::unexpected(ConfigError{"epoch.utc", jd.error().field + ": " + jd.error().message});
  std::optional<astro::Sgp4> sgp4;
  if (config.orbit.kind == OrbitConfig::Kind::Tle) {
    const auto tle = astro::parseTle(config.orbit.tle.line1, config.orbit.tle.line2);
    if (!tle) return tl::unexpected(ConfigError{"orbit.tle", tle.error().field + ": " + tle.error().message});
    auto prop = astro::Sgp4::create(*tle);
    if (!prop) return tl::unexpected(ConfigError{"orbit.tle", "SGP4 initialisation: " + prop.error().message});
    sgp4 = std::move(*prop);
  }
  const auto year = astro::decimalYear(*jd);
  if (!year) return tl::unexpected(ConfigError{"epoch.utc", year.error().message});
  const auto coeffs = astro::IgrfModel::builtin().coefficientsAt(*year);
  if (!coeffs) return tl::unexpected(ConfigError{"epoch.utc", "IGRF-14: " + coeffs.error().message});
  auto eph = std::make_shared<AstroEphemeris>(config, *jd, *year, std::move(sgp4), *coeffs);
  const EnvironmentSample s0 = eph->at(0);
  if (!s0.ok) return tl::unexpected(ConfigError{"orbit", "environment models fail at the epoch"});
  return std::shared_ptr<const Ephemeris>(std::move(eph));
}

}  // namespace adcs::plant
