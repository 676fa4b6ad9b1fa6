#pragma once
/// @file package_data_dir.hpp
/// The registration of an installed package's shipped data (dataDir(), data_dir.hpp, place 2).
/// The CMake package adds `lib/cmake/motomu/motomu_package_data.cpp` to every program that
/// links a motomu target: it calls setPackageDataDir() with the package's `share/motomu`
/// (found relative to motomuConfig.cmake) before main, so the static libraries find the data of
/// the prefix they were installed in, wherever the program sits and runs.

#include <string>

namespace motomu {

/// Registers the shipped-data root of the installed package; an empty `dir` removes it. A
/// program built with `find_package(motomu)` does not call it itself.
void setPackageDataDir(const std::string& dir);

}  // namespace motomu
