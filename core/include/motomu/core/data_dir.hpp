#pragma once
/// @file data_dir.hpp
/// Where the shipped data lives (bikes, tyres, estimator configs, suites, scenarios, wetness
/// models, plot scripts): found at run time, so the same binaries work from the build tree and
/// from any install prefix.

#include <string>
#include <vector>

namespace motomu {

/// The shipped-data root, the first of these that holds `benchmarks/estimators/`:
///   1. the environment variable MOTOMU_DATA_DIR (used as given, even if it holds nothing);
///   2. the installed package's data, registered before main in a program built with
///      `find_package(motomu)` (package_data_dir.hpp), wherever the program sits and runs;
///   3. `A/share/motomu` for A = the directory of the binary holding this library (a shared
///      object such as the Python module, or the executable) and up to three of its parents:
///      an install prefix or the build tree (CMake links `build/share/motomu` to the source);
///   4. the install location configured at build time (`CMAKE_INSTALL_FULL_DATADIR/motomu`).
/// When none holds the data, the last is returned, so a missing file names where it was sought.
std::string dataDir();

/// Every location dataDir() looks at, in order (for error messages and `motomu --data-dir`).
std::vector<std::string> dataDirCandidates();

/// Absolute path of a shipped file below dataDir(), e.g. dataPath("data/bikes/sport_tourer.yaml").
std::string dataPath(const std::string& relative);

}  // namespace motomu
