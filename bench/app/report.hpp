#pragma once
// `adcs-bench report DIR`: prints the headline numbers of DIR/metrics.json and writes DIR/index.html
// (the metrics table and the run's files). Plots are not produced yet (docs/running.md).
#include <string>

namespace adcs::bench {
int writeReport(const std::string& dir);
}
