#pragma once
// Where the programs find their data (issue 16: an installable, relocatable bench). The data tree holds
//   config/spacecraft/*.toml, config/flight/*.toml, config/scenarios/*.toml, protocol/adcs.dbc,
//   bench/report.py, docs/
// and is found, in this order:
//   1. $ADCS_HIL_DATA_DIR (any tree of that layout, e.g. a source checkout);
//   2. <directory of the running executable>/../share/adcs-hil: the installed layout
//      (PREFIX/bin/adcs-bench, PREFIX/share/adcs-hil/...) and the build tree's (build/bin and
//      build/share/adcs-hil, whose entries link to the source tree; see cmake/AdcsInstall.cmake).
// Never an absolute path compiled into the program, so an installed tree can be moved or copied.
#include <filesystem>
#include <string_view>

namespace adcs::paths {

inline constexpr const char* kDataDirVariable = "ADCS_HIL_DATA_DIR";

// The data tree's root (not checked for existence: the reader of a file there reports a missing file).
std::filesystem::path dataDir();
// dataDir() / relative, e.g. dataFile("config/spacecraft").
std::filesystem::path dataFile(std::string_view relative);

}  // namespace adcs::paths
