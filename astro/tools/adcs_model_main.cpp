// adcs-model: command-line view of the astro models (issue #3). One JSON object per line on stdout;
// a bad command line or input prints one line on stderr and exits non-zero.
#include <iostream>

#include <CLI/CLI.hpp>

#include "model_commands.hpp"

int main(int argc, char** argv) {
  using namespace adcs::astro::tools;
  CLI::App app{"adcs-model: SGP4, IGRF-14, sun, eclipse and orbit frames of adcs_astro as JSON lines"};
  app.require_subcommand(1);

  Sgp4Args sgp4;
  auto* cSgp4 = app.add_subcommand("sgp4", "propagate a TLE (TEME, km, km/s)");
  cSgp4->add_option("--line1", sgp4.line1, "TLE line 1");
  cSgp4->add_option("--line2", sgp4.line2, "TLE line 2");
  cSgp4->add_option("--minutes", sgp4.minutes, "comma-separated minutes since epoch")->delimiter(',');
  cSgp4->add_option("--verify", sgp4.verifyFile, "run a Vallado-format verification file");
  cSgp4->add_flag("--no-checksum", sgp4.noChecksum, "do not verify the TLE checksums");

  IgrfArgs igrf;
  auto* cIgrf = app.add_subcommand("igrf", "IGRF-14 field in nT (geocentric NED, or geodetic NED with --geodetic)");
  cIgrf->add_option("--year", igrf.year, "decimal year")->required();
  cIgrf->add_option("--lat-deg", igrf.lat_deg, "latitude [deg] (geocentric, or geodetic with --geodetic)")->required();
  cIgrf->add_option("--lon-deg", igrf.lon_deg, "east longitude [deg]")->required();
  auto* radius = cIgrf->add_option("--radius-km", igrf.radius_km, "geocentric radius [km]");
  auto* geod = cIgrf->add_flag("--geodetic", igrf.geodetic, "geodetic input/output (WGS-84)");
  cIgrf->add_option("--alt-km", igrf.alt_km, "height above the WGS-84 ellipsoid [km] (with --geodetic)")->needs(geod);
  radius->excludes(geod);
  cIgrf->add_option("--degree", igrf.degree, "truncation degree 1..13");
  cIgrf->add_flag("--extrapolate", igrf.extrapolate, "allow dates outside 1900..2030");

  SunArgs sun;
  auto* cSun = app.add_subcommand("sun", "low-precision Sun (JNANAM Algorithm 1), mean-of-date axes");
  cSun->add_option("--utc", sun.utc, "UTC instant, YYYY-MM-DDTHH:MM:SSZ")->required();

  EclipseArgs ecl;
  auto* cEcl = app.add_subcommand("eclipse", "Earth shadow at a position (same frame as the Sun vector)");
  cEcl->add_option("--utc", ecl.utc, "UTC instant, YYYY-MM-DDTHH:MM:SSZ")->required();
  cEcl->add_option("--r-km", ecl.r_km, "position x,y,z [km]")->delimiter(',')->required();

  OrbitFrameArgs of;
  auto* cOf = app.add_subcommand("orbit-frame", "orbit frame attitude q_OI and rate from a TLE");
  cOf->add_option("--line1", of.line1, "TLE line 1")->required();
  cOf->add_option("--line2", of.line2, "TLE line 2")->required();
  cOf->add_option("--minutes", of.minutes, "minutes since epoch")->required();
  cOf->add_option("--convention", of.convention, "jnanam | pegasus");
  cOf->add_flag("--no-checksum", of.noChecksum, "do not verify the TLE checksums");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "adcs-model: " << e.what() << "\n";
    return 2;
  }
  if (cIgrf->parsed() && !igrf.geodetic && radius->count() == 0) {
    std::cerr << "adcs-model: igrf: --radius-km is required without --geodetic\n";
    return 2;
  }
  if (cSgp4->parsed()) return runSgp4(sgp4, std::cout, std::cerr);
  if (cIgrf->parsed()) return runIgrf(igrf, std::cout, std::cerr);
  if (cSun->parsed()) return runSun(sun, std::cout, std::cerr);
  if (cEcl->parsed()) return runEclipse(ecl, std::cout, std::cerr);
  if (cOf->parsed()) return runOrbitFrame(of, std::cout, std::cerr);
  return 2;
}
