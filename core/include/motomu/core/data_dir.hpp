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
///   2. the data of the installed package the program was built against: a program that links
///      motomu through `find_package(motomu)` compiles one source of the package
///      (`lib/cmake/motomu/motomu_package_data.cpp`) that registers `share/motomu` of the prefix
///      the package was found in before main runs (setPackageDataDir()), wherever the prefix was
///      installed (`cmake --install --prefix`) and wherever the program runs from;
///   3. `A/share/motomu` for A = the directory of the binary holding this library (a shared
///      object such as the Python module, or the executable) and up to three of its parents:
///      an install prefix (`bin/motomu` -> `share/motomu`, `lib/python3.X/dist-packages/motomu.so`
///      -> `share/motomu`) or the build tree (CMake links `build/share/motomu` to the source);
///   4. the install location configured at build time (`CMAKE_INSTALL_FULL_DATADIR/motomu`), for
///      programs linking the installed libraries without the CMake package.
/// When none holds the data, the last is returned, so a missing file names where it was sought.
std::string dataDir();

/// Every location dataDir() looks at, in order (for error messages and `motomu --data-dir`).
std::vector<std::string> dataDirCandidates();

/// Absolute path of a shipped file below dataDir(), e.g. dataPath("data/bikes/sport_tourer.yaml").
std::string dataPath(const std::string& relative);

/// Registers the shipped-data root of the installed package (candidate 2 of dataDir()); an
/// empty `dir` removes it. Called before main by the source the CMake package adds to every
/// program that links motomu; a program using the package does not call it itself.
void setPackageDataDir(const std::string& dir);

}  // namespace motomu
