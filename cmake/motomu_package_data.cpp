/// @file motomu_package_data.cpp
/// Compiled into every program that links motomu through its CMake package (motomuConfig.cmake
/// adds it to the targets' INTERFACE_SOURCES with MOTOMU_PACKAGE_DATA_DIR, the package's
/// share/motomu found relative to the config file): registers that directory with dataDir()
/// before main and before the program's own static initialisers (constructor priority 101, the
/// first one open to programs), so the static libraries find the data of the prefix they were
/// installed in, wherever the program runs. Internal linkage: any number of targets of one
/// program may compile it.
#include "motomu/core/package_data_dir.hpp"

#ifndef MOTOMU_PACKAGE_DATA_DIR
#error "MOTOMU_PACKAGE_DATA_DIR is set by motomuConfig.cmake"
#endif

namespace {

__attribute__((constructor(101))) void registerMotomuPackageData() {
  motomu::setPackageDataDir(MOTOMU_PACKAGE_DATA_DIR);
}

}  // namespace
