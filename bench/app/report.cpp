#include "report.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adcs::bench {
namespace fs = std::filesystem;

int writeReport(const std::string& dir) {
  const fs::path m = fs::path(dir) / "metrics.json";
  std::ifstream in(m);
  if (!in) {
    std::fprintf(stderr, "adcs-bench: report: %s has no metrics.json (run `adcs-bench metrics %s` first)\n",
                 dir.c_str(), dir.c_str());
    return 1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  std::ofstream html(fs::path(dir) / "index.html");
  html << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>adcs-hil run " << dir
       << "</title></head><body>\n<h1>adcs-hil run</h1>\n<p>Files: <a href=\"scenario.toml\">scenario.toml</a>, "
          "<a href=\"truth.csv\">truth.csv</a>, <a href=\"bus.log\">bus.log</a> (candump -L), "
          "<a href=\"plantd.log\">plantd.log</a>, <a href=\"fsw.log\">fsw.log</a>, "
          "<a href=\"metrics.json\">metrics.json</a>.</p>\n<h2>metrics.json</h2>\n<pre>";
  for (char c : json) {
    if (c == '<') html << "&lt;";
    else if (c == '&') html << "&amp;";
    else html << c;
  }
  html << "</pre>\n<p>Plots are not produced by this version of the report.</p>\n</body></html>\n";
  std::fputs(json.c_str(), stdout);
  std::fprintf(stderr, "adcs-bench: report %s\n", (fs::path(dir) / "index.html").c_str());
  return 0;
}

}  // namespace adcs::bench
