// TOML loaders of adcs_plant_config (schema: docs/plant.md "Configuration files").
// Every table read here is checked for unknown keys; errors name the dotted key and the reason.
#include "adcs/plant/config_loader.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>

#include "adcs/astro/time.hpp"
#include "adcs/plant/plant.hpp"
#include "adcs/astro/tle.hpp"

#include "adcs/paths/data_dir.hpp"
#ifdef ADCS_SPACECRAFT_DIR
#error "the spacecraft directory comes from adcs::paths::dataDir(), never from a compiled-in path"
#endif

namespace adcs::plant {
namespace {

constexpr double kDegToRad = 0.017453292519943295;
using Unexpected = tl::unexpected<ConfigError>;

// Reads typed values from one table and remembers which keys were used.
class Reader {
 public:
  Reader(const toml::table* table, std::string path) : t_(table), path_(std::move(path)) {}
  [[nodiscard]] bool present() const { return t_ != nullptr; }
  [[nodiscard]] std::string key(std::string_view k) const { return path_.empty() ? std::string(k) : path_ + "." + std::string(k); }
  [[nodiscard]] const toml::node* node(std::string_view k) {
    used_.insert(std::string(k));
    return t_ ? t_->get(k) : nullptr;
  }
  [[nodiscard]] bool has(std::string_view k) const { return t_ && t_->contains(k); }

  tl::expected<void, ConfigError> number(std::string_view k, double& out, double scale = 1.0) {
    const toml::node* n = node(k);
    if (!n) return {};
    if (auto v = n->value<double>()) {
      if (!std::isfinite(*v)) return Unexpected(ConfigError{key(k), "must be a finite number"});
      out = *v * scale;
      return {};
    }
    return Unexpected(ConfigError{key(k), "must be a number"});
  }
  tl::expected<void, ConfigError> integer(std::string_view k, std::int64_t& out) {
    const toml::node* n = node(k);
    if (!n) return {};
    if (auto v = n->as_integer()) {
      out = v->get();
      return {};
    }
    return Unexpected(ConfigError{key(k), "must be an integer"});
  }
  tl::expected<void, ConfigError> boolean(std::string_view k, bool& out) {
    const toml::node* n = node(k);
    if (!n) return {};
    if (auto v = n->as_boolean()) {
      out = v->get();
      return {};
    }
    return Unexpected(ConfigError{key(k), "must be true or false"});
  }
  tl::expected<void, ConfigError> string(std::string_view k, std::string& out) {
    const toml::node* n = node(k);
    if (!n) return {};
    if (auto v = n->as_string()) {
      out = v->get();
      return {};
    }
    return Unexpected(ConfigError{key(k), "must be a string"});
  }
  template <int N>
  tl::expected<void, ConfigError> vector(std::string_view k, Eigen::Matrix<double, N, 1>& out, double scale = 1.0) {
    const toml::node* n = node(k);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a || a->size() != static_cast<std::size_t>(N))
      return Unexpected(ConfigError{key(k), "must be an array of " + std::to_string(N) + " numbers"});
    for (int i = 0; i < N; ++i) {
      auto v = (*a)[static_cast<std::size_t>(i)].value<double>();
      if (!v || !std::isfinite(*v)) return Unexpected(ConfigError{key(k), "element " + std::to_string(i) + " must be a finite number"});
      out[i] = *v * scale;
    }
    return {};
  }
  tl::expected<void, ConfigError> matrix3(std::string_view k, Eigen::Matrix3d& out) {
    const toml::node* n = node(k);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) return Unexpected(ConfigError{key(k), "must be a 3x3 array of arrays"});
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::array* row = (*a)[i].as_array();
      if (!row || row->size() != 3) return Unexpected(ConfigError{key(k), "row " + std::to_string(i) + " must have 3 numbers"});
      for (std::size_t j = 0; j < 3; ++j) {
        auto v = (*row)[j].value<double>();
        if (!v || !std::isfinite(*v)) return Unexpected(ConfigError{key(k), "element must be a finite number"});
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
      }
    }
    return {};
  }
  // The first key of the table that no reader call asked for.
  tl::expected<void, ConfigError> finish() const {
    if (!t_) return {};
    for (const auto& [k, v] : *t_) {
      if (!used_.count(std::string(k.str()))) return Unexpected(ConfigError{key(k.str()), "unknown key"});
    }
    return {};
  }
  void markUsed(std::string_view k) { used_.insert(std::string(k)); }

 private:
  const toml::table* t_;
  std::string path_;
  std::set<std::string> used_;
};

#define ADCS_TRY(expr)                                   \
  do {                                                   \
    if (auto adcs_r_ = (expr); !adcs_r_) return Unexpected(adcs_r_.error()); \
  } while (false)

const toml::table* subTable(const toml::table& t, std::string_view k) {
  const toml::node* n = t.get(k);
  return n ? n->as_table() : nullptr;
}

tl::expected<void, ConfigError> requireTable(const toml::table& t, std::string_view k, std::string path) {
  const toml::node* n = t.get(k);
  if (n && !n->is_table()) return Unexpected(ConfigError{path, "must be a table"});
  return {};
}

tl::expected<int, ConfigError> parseAxis(Reader& r, std::string_view k) {
  const toml::node* n = r.node(k);
  if (!n) return Unexpected(ConfigError{r.key(k), "required"});
  if (auto s = n->value<std::string>()) {
    if (*s == "x") return 0;
    if (*s == "y") return 1;
    if (*s == "z") return 2;
  }
  return Unexpected(ConfigError{r.key(k), "must be \"x\", \"y\" or \"z\""});
}

// ------------------------------------------------------------------------------------ spacecraft tables
tl::expected<void, ConfigError> readCoil(const toml::table& t, const std::string& path, CoilConfig& c) {
  Reader r(&t, path);
  ADCS_TRY(r.string("name", c.name));
  std::string kind = "air";
  ADCS_TRY(r.string("kind", kind));
  if (kind == "rod") c.kind = CoilKind::Rod;
  else if (kind == "air" || kind == "pcb") c.kind = CoilKind::AirCoil;
  else return Unexpected(ConfigError{r.key("kind"), "must be \"rod\", \"air\" or \"pcb\""});
  auto axis = parseAxis(r, "axis");
  if (!axis) return Unexpected(axis.error());
  c.axis = *axis;
  ADCS_TRY(r.number("polarity", c.polarity));
  std::int64_t turns = 0;
  if (!r.has("turns")) return Unexpected(ConfigError{r.key("turns"), "required"});
  ADCS_TRY(r.integer("turns", turns));
  if (turns <= 0 || turns > 100000) return Unexpected(ConfigError{r.key("turns"), "must be in 1..100000"});
  c.turns = static_cast<int>(turns);
  for (const char* req : {"area_m2", "resistance_ohm", "supply_voltage_V"})
    if (!r.has(req)) return Unexpected(ConfigError{r.key(req), "required"});
  ADCS_TRY(r.number("area_m2", c.area_m2));
  ADCS_TRY(r.number("rod_length_m", c.rodLength_m));
  ADCS_TRY(r.number("rod_diameter_m", c.rodDiameter_m));
  ADCS_TRY(r.number("resistance_ohm", c.resistance_Ohm));
  ADCS_TRY(r.number("inductance_H", c.inductance_H));
  ADCS_TRY(r.number("max_dipole_Am2", c.maxDipole_Am2));
  ADCS_TRY(r.number("rated_current_A", c.ratedCurrent_A));
  ADCS_TRY(r.number("supply_voltage_V", c.supplyVoltage_V));
  return r.finish();
}

tl::expected<void, ConfigError> readSensors(const toml::table* t, SensorConfig& s) {
  if (!t) return {};
  Reader top(t, "sensors");
  for (const char* k : {"magnetometer", "gyroscope", "sun", "temperature", "gnss", "battery"}) {
    top.markUsed(k);
    ADCS_TRY(requireTable(*t, k, std::string("sensors.") + k));
  }
  ADCS_TRY(top.finish());
  {
    Reader r(subTable(*t, "magnetometer"), "sensors.magnetometer");
    auto& m = s.magnetometer;
    ADCS_TRY(r.number("noise_sigma_T", m.noiseSigma_T));
    ADCS_TRY(r.number("resolution_T", m.resolution_T));
    ADCS_TRY(r.vector<3>("range_T", m.range_T));
    ADCS_TRY(r.number("zero_offset_bound_T", m.zeroOffsetBound_T));
    ADCS_TRY(r.number("scale_error_bound", m.scaleErrorBound));
    ADCS_TRY(r.number("misalignment_bound_deg", m.misalignmentBound_rad, kDegToRad));
    ADCS_TRY(r.number("sensitivity_temp_drift_per_K", m.sensitivityTempDrift_per_K));
    ADCS_TRY(r.matrix3("mtq_coupling_T_per_Am2", m.mtqCoupling_T_per_Am2));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(*t, "gyroscope"), "sensors.gyroscope");
    auto& g = s.gyroscope;
    double rangeDps = gyroRangeDps(g.range);
    ADCS_TRY(r.number("range_dps", rangeDps));
    bool found = false;
    for (int k = 0; k < 5; ++k) {
      if (gyroRangeDps(static_cast<GyroRange>(k)) == rangeDps) {
        g.range = static_cast<GyroRange>(k);
        found = true;
      }
    }
    if (!found) return Unexpected(ConfigError{"sensors.gyroscope.range_dps", "must be 125, 250, 500, 1000 or 2000"});
    ADCS_TRY(r.number("noise_density_dps_sqrtHz", g.arwDensity_radpsPerRtHz, kDegToRad));
    ADCS_TRY(r.number("bias_random_walk_rad_s2_sqrtHz", g.biasRandomWalk_radps2PerRtHz));
    ADCS_TRY(r.number("zero_rate_offset_bound_dps", g.zeroRateOffsetBound_radps, kDegToRad));
    ADCS_TRY(r.number("offset_temp_drift_bound_dps_K", g.offsetTempDriftBound_radpsPerK, kDegToRad));
    ADCS_TRY(r.number("cross_axis_bound", g.crossAxisBound));
    ADCS_TRY(r.number("scale_error_bound", g.scaleErrorBound));
    ADCS_TRY(r.number("sensitivity_temp_drift_per_K", g.sensitivityTempDrift_per_K));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(*t, "sun"), "sensors.sun");
    auto& c = s.sunSensor;
    std::int64_t n = c.photodiodesPerPanel;
    ADCS_TRY(r.integer("photodiodes_per_panel", n));
    if (n < 1 || n > kMaxDiodesPerPanel) return Unexpected(ConfigError{r.key("photodiodes_per_panel"), "must be 1 or 2"});
    c.photodiodesPerPanel = static_cast<int>(n);
    ADCS_TRY(r.number("field_of_view_half_angle_deg", c.fieldOfViewHalfAngle_rad, kDegToRad));
    ADCS_TRY(r.number("radiant_area_mm2", c.radiantArea_m2, 1e-6));
    ADCS_TRY(r.number("responsivity_A_W", c.responsivity_A_W));
    ADCS_TRY(r.number("shot_noise_fraction", c.shotNoiseFraction));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(*t, "temperature"), "sensors.temperature");
    auto& c = s.temperature;
    ADCS_TRY(r.number("lsb_K", c.lsb_K));
    ADCS_TRY(r.number("offset_bound_K", c.offsetBound_K));
    ADCS_TRY(r.number("raw_zero_K", c.rawZero_K));
    ADCS_TRY(r.number("sunlit_K", c.sunlitTemperature_K));
    ADCS_TRY(r.number("eclipse_K", c.eclipseTemperature_K));
    ADCS_TRY(r.number("time_constant_s", c.timeConstant_s));
    ADCS_TRY(r.number("initial_K", c.initial_K));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(*t, "gnss"), "sensors.gnss");
    ADCS_TRY(r.number("position_sigma_m", s.gnss.positionSigma_m));
    ADCS_TRY(r.number("velocity_sigma_m_s", s.gnss.velocitySigma_mps));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(*t, "battery"), "sensors.battery");
    if (const toml::node* n = r.node("profile")) {
      const toml::array* a = n->as_array();
      if (!a || a->empty()) return Unexpected(ConfigError{r.key("profile"), "must be a non-empty array of [t_s, soc] pairs"});
      s.battery.profile.clear();
      for (const toml::node& e : *a) {
        const toml::array* p = e.as_array();
        if (!p || p->size() != 2 || !(*p)[0].value<double>() || !(*p)[1].value<double>())
          return Unexpected(ConfigError{r.key("profile"), "each entry must be [t_s, soc]"});
        s.battery.profile.push_back({*(*p)[0].value<double>(), *(*p)[1].value<double>()});
      }
    }
    ADCS_TRY(r.finish());
  }
  return {};
}

tl::expected<void, ConfigError> readSpacecraftTables(const toml::table& t, SpacecraftConfig& s) {
  {
    Reader r(subTable(t, "spacecraft"), "spacecraft");
    ADCS_TRY(r.string("name", s.name));
    std::string ignored;
    ADCS_TRY(r.string("description", ignored));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(t, "mass"), "mass");
    ADCS_TRY(r.number("mass_kg", s.mass.mass_kg));
    ADCS_TRY(r.matrix3("inertia_kg_m2", s.mass.inertia_B_kgm2));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(t, "geometry"), "geometry");
    ADCS_TRY(r.vector<3>("size_m", s.geometry.size_m));
    ADCS_TRY(r.vector<3>("geometric_centre_m", s.geometry.geometricCentre_m));
    ADCS_TRY(r.vector<3>("centre_of_mass_m", s.geometry.centreOfMass_m));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(t, "environment"), "environment");
    auto& e = s.environment;
    ADCS_TRY(r.number("earth_radius_m", e.earthRadius_m));
    ADCS_TRY(r.number("gravitational_constant", e.gravitationalConstant));
    ADCS_TRY(r.number("earth_mass_kg", e.earthMass_kg));
    ADCS_TRY(r.number("solar_flux_W_m2", e.solarFlux_W_m2));
    ADCS_TRY(r.number("speed_of_light_m_s", e.speedOfLight_mps));
    ADCS_TRY(r.number("atmosphere_density0_kg_m3", e.atmosphereDensity0_kg_m3));
    ADCS_TRY(r.number("atmosphere_reference_altitude_km", e.atmosphereReferenceAltitude_m, 1e3));
    ADCS_TRY(r.number("atmosphere_scale_height_km", e.atmosphereScaleHeight_m, 1e3));
    ADCS_TRY(r.number("albedo_reflectivity", e.albedoReflectivity));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(t, "disturbances"), "disturbances");
    auto& d = s.disturbances;
    ADCS_TRY(r.number("drag_coefficient", d.dragCoefficient));
    ADCS_TRY(r.number("srp_reflection_coefficient", d.srpReflectionCoefficient));
    ADCS_TRY(r.vector<3>("residual_dipole_const_Am2", d.residualDipoleConst_B_Am2));
    ADCS_TRY(r.number("residual_dipole_var_fraction", d.residualDipoleVarFraction));
    ADCS_TRY(r.number("residual_dipole_var_time_constant_s", d.residualDipoleVarTimeConstant_s));
    ADCS_TRY(r.number("torque_noise_psd_N2m2_Hz", d.torqueNoisePsd_N2m2_Hz));
    ADCS_TRY(r.number("torque_noise_sample_time_s", d.torqueNoiseSampleTime_s));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(t, "actuators"), "actuators");
    ADCS_TRY(r.number("pwm_frequency_Hz", s.actuators.pwmFrequency_Hz));
    if (const toml::node* n = r.node("coil")) {
      const toml::array* a = n->as_array();
      if (!a || !a->is_array_of_tables()) return Unexpected(ConfigError{"actuators.coil", "must be an array of tables ([[actuators.coil]])"});
      s.actuators.coils.clear();
      for (std::size_t k = 0; k < a->size(); ++k) {
        CoilConfig c;
        ADCS_TRY(readCoil(*(*a)[k].as_table(), "actuators.coil[" + std::to_string(k) + "]", c));
        s.actuators.coils.push_back(c);
      }
    }
    ADCS_TRY(r.finish());
  }
  ADCS_TRY(readSensors(subTable(t, "sensors"), s.sensors));
  return {};
}

// ------------------------------------------------------------------------------------ orbit / epoch
tl::expected<void, ConfigError> readOrbit(const toml::table* t, OrbitConfig& o) {
  if (!t) return {};
  Reader r(t, "orbit");
  std::string kind = o.kind == OrbitConfig::Kind::Tle ? "tle" : "circular";
  ADCS_TRY(r.string("kind", kind));
  if (kind == "tle") {
    o.kind = OrbitConfig::Kind::Tle;
    if (!r.has("line1") || !r.has("line2")) return Unexpected(ConfigError{"orbit.line1", "a TLE orbit needs line1 and line2"});
    ADCS_TRY(r.string("line1", o.tle.line1));
    ADCS_TRY(r.string("line2", o.tle.line2));
    const auto tle = astro::parseTle(o.tle.line1, o.tle.line2);
    if (!tle) return Unexpected(ConfigError{"orbit." + tle.error().field, tle.error().message});
  } else if (kind == "circular") {
    o.kind = OrbitConfig::Kind::Circular;
    auto& c = o.circular;
    ADCS_TRY(r.number("altitude_km", c.altitude_m, 1e3));
    ADCS_TRY(r.number("inclination_deg", c.inclination_rad, kDegToRad));
    ADCS_TRY(r.number("raan0_deg", c.raan0_rad, kDegToRad));
    ADCS_TRY(r.number("anomaly0_deg", c.anomaly0_rad, kDegToRad));
    ADCS_TRY(r.number("tropical_year_s", c.tropicalYear_s));
    double ecc = 0.0, argp = 0.0;
    ADCS_TRY(r.number("eccentricity", ecc));
    ADCS_TRY(r.number("arg_perigee_deg", argp));
    if (ecc != 0.0) return Unexpected(ConfigError{"orbit.eccentricity", "the circular orbit model (Pegasus eq. 2.15) needs 0"});
    if (argp != 0.0) return Unexpected(ConfigError{"orbit.arg_perigee_deg", "must be 0 for a circular orbit (Pegasus table 4.2)"});
  } else {
    return Unexpected(ConfigError{"orbit.kind", "must be \"tle\" or \"circular\""});
  }
  return r.finish();
}

tl::expected<void, ConfigError> readEpoch(const toml::table* t, UtcEpoch& e, bool& given) {
  if (!t) return {};
  Reader r(t, "epoch");
  const toml::node* n = r.node("utc");
  if (n) {
    astro::CalendarTime c;
    if (auto dt = n->as_date_time()) {
      const toml::date_time& d = dt->get();
      if (d.offset && d.offset->minutes != 0) return Unexpected(ConfigError{"epoch.utc", "must be UTC (Z)"});
      c.year = d.date.year;
      c.month = d.date.month;
      c.dayOfMonth = d.date.day;
      c.hour = d.time.hour;
      c.minute = d.time.minute;
      c.second = static_cast<double>(d.time.second) + static_cast<double>(d.time.nanosecond) * 1e-9;
    } else if (auto s = n->value<std::string>()) {
      const auto p = astro::parseIso8601Utc(*s);
      if (!p) return Unexpected(ConfigError{"epoch.utc", p.error().message});
      c = *p;
    } else {
      return Unexpected(ConfigError{"epoch.utc", "must be a UTC date-time, e.g. 2023-07-02T00:00:00Z"});
    }
    if (const auto jd = astro::julianDateFromCalendar(c); !jd)
      return Unexpected(ConfigError{"epoch.utc", jd.error().field + ": " + jd.error().message});
    e = UtcEpoch{c.year, c.month, c.dayOfMonth, c.hour, c.minute, c.second};
    given = true;
  }
  return r.finish();
}

tl::expected<UtcEpoch, ConfigError> tleEpoch(const TleOrbit& o) {
  const auto tle = astro::parseTle(o.line1, o.line2);
  if (!tle) return Unexpected(ConfigError{"orbit." + tle.error().field, tle.error().message});
  const auto c = astro::calendarFromJulianDate(tle->epochUtc);
  if (!c) return Unexpected(ConfigError{"orbit.line1", "TLE epoch: " + c.error().message});
  return UtcEpoch{c->year, c->month, c->dayOfMonth, c->hour, c->minute, c->second};
}

// ------------------------------------------------------------------------------------ scenario tables
tl::expected<SensorId, ConfigError> sensorIdFrom(const std::string& s, const std::string& key) {
  if (s == "magnetometer") return SensorId::Magnetometer;
  if (s == "gyroscope") return SensorId::Gyroscope;
  if (s == "sun") return SensorId::SunSensor;
  if (s == "temperature") return SensorId::Temperature;
  if (s == "gnss") return SensorId::Gnss;
  if (s == "battery") return SensorId::Battery;
  return Unexpected(ConfigError{key, "must be magnetometer, gyroscope, sun, temperature, gnss or battery"});
}

tl::expected<void, ConfigError> readFaults(const toml::table* t, PlantConfig& cfg) {
  if (!t) return {};
  Reader top(t, "faults");
  if (const toml::node* n = top.node("sensor")) {
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables()) return Unexpected(ConfigError{"faults.sensor", "must be [[faults.sensor]] tables"});
    for (std::size_t k = 0; k < a->size(); ++k) {
      Reader r((*a)[k].as_table(), "faults.sensor[" + std::to_string(k) + "]");
      SensorFault f;
      std::string sensor, kind;
      if (!r.has("sensor") || !r.has("kind")) return Unexpected(ConfigError{r.key("sensor"), "sensor and kind are required"});
      ADCS_TRY(r.string("sensor", sensor));
      auto id = sensorIdFrom(sensor, r.key("sensor"));
      if (!id) return Unexpected(id.error());
      f.sensor = *id;
      ADCS_TRY(r.string("kind", kind));
      if (kind == "off") f.kind = SensorFaultKind::Off;
      else if (kind == "stuck") f.kind = SensorFaultKind::Stuck;
      else if (kind == "offset") f.kind = SensorFaultKind::Offset;
      else if (kind == "spike") f.kind = SensorFaultKind::Spike;
      else if (kind == "noise_scale") f.kind = SensorFaultKind::NoiseScale;
      else if (kind == "intermittent") f.kind = SensorFaultKind::Intermittent;
      else return Unexpected(ConfigError{r.key("kind"), "must be off, stuck, offset, spike, noise_scale or intermittent"});
      ADCS_TRY(r.number("start_s", f.start_s));
      ADCS_TRY(r.number("end_s", f.end_s));
      ADCS_TRY(r.number("probability", f.probability));
      if (const toml::node* v = r.node("value")) {
        if (auto x = v->value<double>()) {
          f.value = Eigen::Vector3d::Constant(*x);
        } else {
          ADCS_TRY(r.vector<3>("value", f.value));
        }
      } else if (f.kind == SensorFaultKind::Offset || f.kind == SensorFaultKind::Spike || f.kind == SensorFaultKind::NoiseScale) {
        return Unexpected(ConfigError{r.key("value"), "required for kind " + kind});
      }
      if (const toml::node* p = r.node("panel")) {
        const auto s = p->value<std::string>();
        const char* names[kSunPanels] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
        int found = -1;
        for (int i = 0; i < kSunPanels; ++i)
          if (s && *s == names[i]) found = i;
        if (found < 0) return Unexpected(ConfigError{r.key("panel"), "must be one of +X, -X, +Y, -Y, +Z, -Z"});
        f.panel = found;
      }
      ADCS_TRY(r.finish());
      cfg.sensorFaults.push_back(f);
    }
  }
  if (const toml::node* n = top.node("actuator")) {
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables()) return Unexpected(ConfigError{"faults.actuator", "must be [[faults.actuator]] tables"});
    for (std::size_t k = 0; k < a->size(); ++k) {
      Reader r((*a)[k].as_table(), "faults.actuator[" + std::to_string(k) + "]");
      ActuatorFault f;
      f.coil = -1;
      if (const toml::node* c = r.node("coil")) {
        if (auto i = c->value<std::int64_t>()) {
          f.coil = static_cast<int>(*i);
        } else if (auto s = c->value<std::string>()) {
          const auto& coils = cfg.spacecraft.actuators.coils;
          for (std::size_t i2 = 0; i2 < coils.size(); ++i2)
            if (coils[i2].name == *s) f.coil = static_cast<int>(i2);
          if (f.coil < 0) return Unexpected(ConfigError{r.key("coil"), "no coil named \"" + *s + "\""});
        }
      }
      if (f.coil < 0) return Unexpected(ConfigError{r.key("coil"), "required: coil index or name"});
      std::string kind;
      ADCS_TRY(r.string("kind", kind));
      if (kind == "open") f.kind = ActuatorFaultKind::Open;
      else if (kind == "stuck") f.kind = ActuatorFaultKind::Stuck;
      else return Unexpected(ConfigError{r.key("kind"), "must be \"open\" or \"stuck\""});
      ADCS_TRY(r.number("start_s", f.start_s));
      ADCS_TRY(r.number("end_s", f.end_s));
      if (r.has("duty")) {
        double d = 0.0;
        ADCS_TRY(r.number("duty", d));
        f.stuckDuty = d;
      }
      ADCS_TRY(r.finish());
      cfg.actuatorFaults.push_back(f);
    }
  }
  return top.finish();
}

// Overlay: keys of `over` replace those of `base`, tables merge recursively.
void overlay(toml::table& base, const toml::table& over) {
  for (const auto& [k, v] : over) {
    toml::node* existing = base.get(k);
    if (existing && existing->is_table() && v.is_table()) {
      overlay(*existing->as_table(), *v.as_table());
    } else {
      base.insert_or_assign(k, v);
    }
  }
}

}  // namespace

tl::expected<toml::table, ConfigError> parseToml(std::string_view text, std::string_view sourceName) {
  try {
    return toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " (" << sourceName << ":" << e.source().begin.line << ":" << e.source().begin.column << ")";
    return Unexpected(ConfigError{"", os.str()});
  }
}

namespace {
tl::expected<toml::table, ConfigError> parseFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Unexpected(ConfigError{"", "cannot read " + file.string()});
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseToml(ss.str(), file.string());
}

// Spacecraft file and its default orbit/epoch.
struct SpacecraftFile {
  SpacecraftConfig spacecraft;
  OrbitConfig orbit;
  UtcEpoch epoch;
  bool epochGiven = false;
};

tl::expected<SpacecraftFile, ConfigError> loadSpacecraftWithDefaults(const toml::table& t) {
  Reader top(&t, "");
  for (const char* k : {"spacecraft", "mass", "geometry", "environment", "disturbances", "actuators", "sensors", "orbit", "epoch"}) {
    top.markUsed(k);
    ADCS_TRY(requireTable(t, k, k));
  }
  ADCS_TRY(top.finish());
  SpacecraftFile f;
  ADCS_TRY(readSpacecraftTables(t, f.spacecraft));
  ADCS_TRY(readOrbit(subTable(t, "orbit"), f.orbit));
  ADCS_TRY(readEpoch(subTable(t, "epoch"), f.epoch, f.epochGiven));
  return f;
}
}  // namespace

tl::expected<SpacecraftConfig, ConfigError> loadSpacecraft(const toml::table& table) {
  auto f = loadSpacecraftWithDefaults(table);
  if (!f) return Unexpected(f.error());
  return f->spacecraft;
}

tl::expected<SpacecraftConfig, ConfigError> loadSpacecraftFile(const std::filesystem::path& file) {
  auto t = parseFile(file);
  if (!t) return Unexpected(t.error());
  return loadSpacecraft(*t);
}

// The data tree of the installed or built programs (paths/data_dir.hpp), so a moved tree still finds it.
std::filesystem::path defaultSpacecraftDir() { return adcs::paths::dataFile("config/spacecraft"); }

namespace {
tl::expected<PlantConfig, ConfigError> loadScenario(const toml::table& scenario, const std::filesystem::path& spacecraftDir,
                                                    const std::filesystem::path& baseDir) {
  for (const char* k : {"spacecraft", "orbit", "epoch", "initial", "integration", "models", "disturbances",
                        "environment", "sensors", "actuators", "faults"}) {
    ADCS_TRY(requireTable(scenario, k, k));
  }
  // [spacecraft]: which file, resolved against spacecraftDir.
  std::filesystem::path file = spacecraftDir / "jnanam.toml";
  {
    Reader r(subTable(scenario, "spacecraft"), "spacecraft");
    std::string name, path;
    ADCS_TRY(r.string("name", name));
    ADCS_TRY(r.string("file", path));
    if (!name.empty() && !path.empty()) return Unexpected(ConfigError{"spacecraft.file", "give either name or file"});
    if (!name.empty()) {
      if (name.find_first_of("/\\.") != std::string::npos) return Unexpected(ConfigError{"spacecraft.name", "must be a bare name like \"jnanam\""});
      file = spacecraftDir / (name + ".toml");
    }
    if (!path.empty()) {
      file = path;
      if (file.is_relative() && !baseDir.empty()) file = baseDir / file;  // relative to the scenario file
    }
    ADCS_TRY(r.finish());
  }
  auto base = parseFile(file);
  if (!base) return Unexpected(ConfigError{"spacecraft", base.error().message()});
  // Scenario overrides of the spacecraft tables.
  for (const char* k : {"disturbances", "environment", "sensors", "actuators"}) {
    if (const toml::table* over = subTable(scenario, k)) {
      toml::node* existing = base->get(k);
      if (existing && existing->is_table()) overlay(*existing->as_table(), *over);
      else base->insert_or_assign(k, *over);
    }
  }
  auto sc = loadSpacecraftWithDefaults(*base);
  if (!sc) return Unexpected(sc.error());

  PlantConfig cfg;
  cfg.spacecraft = sc->spacecraft;
  cfg.orbit = sc->orbit;
  bool epochGiven = sc->epochGiven;
  cfg.epoch = sc->epoch;
  if (const toml::table* o = subTable(scenario, "orbit")) {
    OrbitConfig orbit;  // a scenario orbit replaces the spacecraft's default entirely
    orbit.kind = OrbitConfig::Kind::Tle;
    if (!o->contains("kind")) return Unexpected(ConfigError{"orbit.kind", "required (\"tle\" or \"circular\")"});
    ADCS_TRY(readOrbit(o, orbit));
    cfg.orbit = orbit;
    epochGiven = false;
  }
  bool scenarioEpoch = false;
  ADCS_TRY(readEpoch(subTable(scenario, "epoch"), cfg.epoch, scenarioEpoch));
  epochGiven = epochGiven || scenarioEpoch;
  if (!epochGiven) {
    if (cfg.orbit.kind != OrbitConfig::Kind::Tle) return Unexpected(ConfigError{"epoch.utc", "required for a circular orbit"});
    auto e = tleEpoch(cfg.orbit.tle);
    if (!e) return Unexpected(e.error());
    cfg.epoch = *e;
  }
  {
    Reader r(subTable(scenario, "initial"), "initial");
    ADCS_TRY(r.vector<4>("q_BI", cfg.initial.q_BI));
    if (r.has("omega_BI_B_rad_s") && r.has("omega_BI_B_dps"))
      return Unexpected(ConfigError{"initial.omega_BI_B_dps", "give omega_BI_B_rad_s or omega_BI_B_dps, not both"});
    ADCS_TRY(r.vector<3>("omega_BI_B_rad_s", cfg.initial.omega_BI_B_radps));
    ADCS_TRY(r.vector<3>("omega_BI_B_dps", cfg.initial.omega_BI_B_radps, kDegToRad));
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(scenario, "integration"), "integration");
    double step = static_cast<double>(cfg.integration.step_ns) * 1e-6;
    double period = static_cast<double>(cfg.integration.controlPeriod_ns) * 1e-6;
    ADCS_TRY(r.number("step_ms", step));
    ADCS_TRY(r.number("control_period_ms", period));
    if (!(step > 0.0 && step <= 1000.0)) return Unexpected(ConfigError{"integration.step_ms", "must be in (0, 1000]"});
    if (!(period >= step && period <= 60000.0)) return Unexpected(ConfigError{"integration.control_period_ms", "must be in [step_ms, 60000]"});
    cfg.integration.step_ns = std::llround(step * 1e6);
    cfg.integration.controlPeriod_ns = std::llround(period * 1e6);
    ADCS_TRY(r.finish());
  }
  {
    Reader r(subTable(scenario, "models"), "models");
    auto& m = cfg.models;
    ADCS_TRY(r.boolean("gravity_gradient", m.gravityGradient));
    ADCS_TRY(r.boolean("aerodynamic", m.aerodynamic));
    ADCS_TRY(r.boolean("solar_pressure", m.solarPressure));
    ADCS_TRY(r.boolean("residual_dipole", m.residualDipole));
    ADCS_TRY(r.boolean("torque_noise", m.torqueNoise));
    ADCS_TRY(r.boolean("magnetorquers", m.magnetorquers));
    ADCS_TRY(r.boolean("albedo", m.albedo));
    ADCS_TRY(r.boolean("eclipse", m.eclipse));
    ADCS_TRY(r.boolean("sensor_noise", m.sensorNoise));
    ADCS_TRY(r.finish());
  }
  ADCS_TRY(readFaults(subTable(scenario, "faults"), cfg));
  if (const toml::node* s = scenario.get("seed")) {
    if (auto i = s->value<std::int64_t>()) {
      cfg.seed = static_cast<std::uint64_t>(*i);
    } else if (const toml::table* st = s->as_table()) {
      Reader r(st, "seed");
      std::int64_t v = 1;
      ADCS_TRY(r.integer("plant", v));
      if (v < 0) return Unexpected(ConfigError{"seed.plant", "must be >= 0"});
      cfg.seed = static_cast<std::uint64_t>(v);
      ADCS_TRY(r.finish());
    } else {
      return Unexpected(ConfigError{"seed", "must be an integer or a table with plant = <integer>"});
    }
  }
  if (auto v = validate(cfg); !v) return Unexpected(v.error());
  return cfg;
}

}  // namespace

tl::expected<PlantConfig, ConfigError> loadPlantScenario(const toml::table& scenario,
                                                         const std::filesystem::path& spacecraftDir) {
  return loadScenario(scenario, spacecraftDir, {});
}

tl::expected<PlantConfig, ConfigError> loadPlantScenarioFile(const std::filesystem::path& file,
                                                             const std::filesystem::path& spacecraftDir) {
  auto t = parseFile(file);
  if (!t) return Unexpected(t.error());
  return loadScenario(*t, spacecraftDir, file.parent_path());
}

}  // namespace adcs::plant
