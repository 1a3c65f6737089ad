#pragma once
// The adcs-model subcommands as functions: they print JSON lines to `out`, one error line to `err`,
// and return the process exit code (0 success, 1 bad input / model error).
#include <iosfwd>
#include <string>
#include <vector>

namespace adcs::astro::tools {

struct Sgp4Args {
  std::string line1;
  std::string line2;
  std::vector<double> minutes;
  std::string verifyFile;
  bool noChecksum{false};
};
struct IgrfArgs {
  double year{0.0};
  double lat_deg{0.0};
  double lon_deg{0.0};
  double radius_km{0.0};
  bool geodetic{false};
  double alt_km{0.0};
  int degree{13};
  bool extrapolate{false};
};
struct SunArgs {
  std::string utc;
};
struct EclipseArgs {
  std::string utc;
  std::vector<double> r_km;
};
struct OrbitFrameArgs {
  std::string line1;
  std::string line2;
  double minutes{0.0};
  std::string convention{"jnanam"};
  bool noChecksum{false};
};

int runSgp4(const Sgp4Args& a, std::ostream& out, std::ostream& err);
int runIgrf(const IgrfArgs& a, std::ostream& out, std::ostream& err);
int runSun(const SunArgs& a, std::ostream& out, std::ostream& err);
int runEclipse(const EclipseArgs& a, std::ostream& out, std::ostream& err);
int runOrbitFrame(const OrbitFrameArgs& a, std::ostream& out, std::ostream& err);

}  // namespace adcs::astro::tools
