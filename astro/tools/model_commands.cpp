// adcs-model subcommands (see issue #3 for the output contract). Formatting only; every model
// call goes through the adcs_astro API and its typed errors.
#include "model_commands.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include "adcs/astro/constants.hpp"
#include "adcs/astro/eclipse.hpp"
#include "adcs/astro/frames.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/igrf.hpp"
#include "adcs/astro/orbit_frame.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/sun.hpp"
#include "adcs/astro/time.hpp"
#include "adcs/astro/tle.hpp"

namespace adcs::astro::tools {
namespace {

// Fixed-point with `decimals` digits, or %g with `decimals` significant digits when decimals < 0.
std::string num(double v, int decimals = -9) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  if (decimals >= 0) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*g", -decimals, v);
  }
  return std::string(buf);
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12e", v);
  return std::string(buf);
}

std::string vec3(const Eigen::Vector3d& v, int decimals = -9) {
  std::string s = "[";
  s += num(v.x(), decimals);
  s += ",";
  s += num(v.y(), decimals);
  s += ",";
  s += num(v.z(), decimals);
  s += "]";
  return s;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o + "\"";
}

int fail(std::ostream& err, const Error& e) {
  err << "adcs-model: " << e.field << ": " << e.message << " (" << errorCodeName(e.code) << ")\n";
  return 1;
}

std::string sgp4Row(const Sgp4& sat, double t, const std::string& satnum, bool& ok) {
  std::string row = "{";
  if (!satnum.empty()) row += "\"satnum\":" + jsonString(satnum) + ",";
  row += "\"tsince_min\":" + num(t, 8) + ",";
  auto st = sat.propagateKm(t);
  if (!st) {
    ok = false;
    return row + "\"error\":" + std::to_string(st.error().sgp4Code) + ",\"message\":" + jsonString(st.error().message) + "}";
  }
  ok = true;
  return row + "\"r_teme_km\":" + vec3(st->r_km, 8) + ",\"v_teme_km_s\":" + vec3(st->v_kmps, 9) + ",\"error\":0}";
}

std::string initErrorRow(const Error& e, const std::string& satnum) {
  std::string row = "{";
  if (!satnum.empty()) row += "\"satnum\":" + jsonString(satnum) + ",";
  return row + "\"tsince_min\":0.00000000,\"error\":" + std::to_string(e.sgp4Code) + ",\"message\":" + jsonString(e.message) + "}";
}

Result<Sgp4> satelliteFrom(const std::string& l1, const std::string& l2, bool noChecksum) {
  auto tle = parseTle(l1, l2, TleParseOptions{!noChecksum});
  if (!tle) return tl::unexpected(tle.error());
  return Sgp4::create(*tle);
}

}  // namespace

int runSgp4(const Sgp4Args& a, std::ostream& out, std::ostream& err) {
  if (!a.verifyFile.empty()) {
    std::ifstream in(a.verifyFile);
    if (!in) return fail(err, Error{ErrorCode::FileError, "verify", "cannot open '" + a.verifyFile + "'", 0});
    std::stringstream ss;
    ss << in.rdbuf();
    auto cases = parseVerificationFile(ss.str());
    if (!cases) return fail(err, cases.error());
    for (const auto& c : *cases) {
      auto sat = Sgp4::create(c.tle);
      if (!sat) {
        if (sat.error().code != ErrorCode::Sgp4Error) return fail(err, sat.error());
        out << initErrorRow(sat.error(), c.tle.satnum) << "\n";
        continue;
      }
      // Vallado's verification driver: t = 0, then start..stop by step, stop at the first error.
      bool ok = true;
      out << sgp4Row(*sat, 0.0, c.tle.satnum, ok) << "\n";
      double t = c.startMinutes;
      if (std::fabs(t) > 1.0e-8) t -= c.stepMinutes;
      while (ok && t < c.stopMinutes) {
        t += c.stepMinutes;
        if (t > c.stopMinutes) t = c.stopMinutes;
        out << sgp4Row(*sat, t, c.tle.satnum, ok) << "\n";
      }
    }
    return 0;
  }
  if (a.line1.empty() || a.line2.empty()) {
    return fail(err, Error{ErrorCode::ParseError, "line1/line2", "--line1 and --line2 are required (or --verify FILE)", 0});
  }
  auto tle = parseTle(a.line1, a.line2, TleParseOptions{!a.noChecksum});
  if (!tle) return fail(err, tle.error());
  auto sat = Sgp4::create(*tle);
  if (!sat) {
    if (sat.error().code != ErrorCode::Sgp4Error) return fail(err, sat.error());
    out << initErrorRow(sat.error(), "") << "\n";
    return 0;
  }
  const std::vector<double> times = a.minutes.empty() ? std::vector<double>{0.0} : a.minutes;
  for (double t : times) {
    if (!std::isfinite(t)) return fail(err, Error{ErrorCode::NotFinite, "minutes", "time is NaN or infinite", 0});
    bool ok = true;
    out << sgp4Row(*sat, t, "", ok) << "\n";
  }
  return 0;
}

int runIgrf(const IgrfArgs& a, std::ostream& out, std::ostream& err) {
  const YearPolicy policy = a.extrapolate ? YearPolicy::Extrapolate : YearPolicy::Strict;
  auto coeffs = IgrfModel::builtin().coefficientsAt(a.year, a.degree, policy);
  if (!coeffs) return fail(err, coeffs.error());
  if (!std::isfinite(a.lat_deg) || !std::isfinite(a.lon_deg)) {
    return fail(err, Error{ErrorCode::NotFinite, "lat-deg/lon-deg", "latitude or longitude is NaN", 0});
  }
  if (std::fabs(a.lat_deg) > 90.0) return fail(err, Error{ErrorCode::OutOfRange, "lat-deg", "latitude outside [-90, 90]", 0});
  Result<Eigen::Vector3d> b;
  if (a.geodetic) {
    b = coeffs->fieldGeodeticNed(Geodetic{a.lat_deg * kDegToRad, a.lon_deg * kDegToRad, a.alt_km * 1e3});
  } else {
    b = coeffs->fieldGeocentricNed(a.radius_km * 1e3, (90.0 - a.lat_deg) * kDegToRad, a.lon_deg * kDegToRad);
  }
  if (!b) return fail(err, b.error());
  const Eigen::Vector3d nT = *b * 1e9;
  out << "{\"north_nT\":" << num(nT.x(), 3) << ",\"east_nT\":" << num(nT.y(), 3)
      << ",\"down_nT\":" << num(nT.z(), 3) << ",\"frame\":\"" << (a.geodetic ? "NED_geodetic" : "NED_geocentric")
      << "\",\"degree\":" << a.degree << "}\n";
  return 0;
}

namespace {
Result<JulianDate> utcDate(const std::string& utc) {
  auto cal = parseIso8601Utc(utc);
  if (!cal) return tl::unexpected(cal.error());
  return julianDateFromCalendar(*cal);
}
}  // namespace

int runSun(const SunArgs& a, std::ostream& out, std::ostream& err) {
  auto jd = utcDate(a.utc);
  if (!jd) return fail(err, jd.error());
  const JulianDate jdUt1 = ut1FromUtc(*jd);
  auto sun = sunPositionMod(jdUt1);
  if (!sun) return fail(err, sun.error());
  auto g = gmst(jdUt1);
  if (!g) return fail(err, g.error());
  out << "{\"unit\":" << vec3(sun->unit_MOD, 12) << ",\"frame\":\"MOD\",\"distance_au\":" << num(sun->distance_au, 9)
      << ",\"gmst_rad\":" << num(*g, 12) << "}\n";
  return 0;
}

int runEclipse(const EclipseArgs& a, std::ostream& out, std::ostream& err) {
  auto jd = utcDate(a.utc);
  if (!jd) return fail(err, jd.error());
  if (a.r_km.size() != 3) return fail(err, Error{ErrorCode::ParseError, "r-km", "expected three components x,y,z", 0});
  auto sun = sunPositionMod(ut1FromUtc(*jd));
  if (!sun) return fail(err, sun.error());
  const Eigen::Vector3d r_I_m = Eigen::Vector3d(a.r_km[0], a.r_km[1], a.r_km[2]) * 1e3;
  auto con = shadowConical(r_I_m, sun->position_MOD());
  if (!con) return fail(err, con.error());
  auto cyl = shadowCylindrical(r_I_m, sun->unit_MOD);
  if (!cyl) return fail(err, cyl.error());
  out << "{\"state\":\"" << shadowStateName(con->state) << "\",\"sun_fraction\":" << num(con->sunFraction, 9)
      << ",\"cylindrical_state\":\"" << shadowStateName(cyl->state) << "\"}\n";
  return 0;
}

int runOrbitFrame(const OrbitFrameArgs& a, std::ostream& out, std::ostream& err) {
  OrbitConvention conv;
  if (a.convention == "jnanam") {
    conv = OrbitConvention::Jnanam;
  } else if (a.convention == "pegasus") {
    conv = OrbitConvention::Pegasus;
  } else {
    return fail(err, Error{ErrorCode::ParseError, "convention", "expected jnanam or pegasus", 0});
  }
  auto sat = satelliteFrom(a.line1, a.line2, a.noChecksum);
  if (!sat) return fail(err, sat.error());
  auto st = sat->propagate(a.minutes);
  if (!st) return fail(err, st.error());
  auto f = orbitFrame(st->r_I_m, st->v_I_mps, conv);
  if (!f) return fail(err, f.error());
  const Eigen::Quaterniond& q = f->q_OI;
  out << "{\"q_OI\":[" << num(q.w(), 12) << "," << num(q.x(), 12) << "," << num(q.y(), 12) << ","
      << num(q.z(), 12) << "],\"omega_OI_O_rad_s\":" << "[" << sci(f->omega_OI_O_radps.x()) << "," << sci(f->omega_OI_O_radps.y()) << "," << sci(f->omega_OI_O_radps.z()) << "]" << ",\"convention\":\""
      << a.convention << "\",\"frame_I\":\"TEME\"}\n";
  return 0;
}

}  // namespace adcs::astro::tools
