cmake_minimum_required(VERSION 3.16)
project(motomu VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MOTOMU_BUILD_TESTS "Build the unit tests" ON)
option(MOTOMU_BUILD_BENCHMARKS "Build the Google-Benchmark micro benchmarks" ON)
option(MOTOMU_BUILD_PYTHON "Build the Python module (python/; skipped when pybind11 is missing)" ON)

add_compile_options(-Wall -Wextra)

# Address + undefined-behaviour sanitizers for the whole build (a separate build directory,
# scripts/test_sanitize.sh); any finding aborts the process, so a test with one fails.
option(MOTOMU_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
# libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh): the sanitizers on everything, the
# fuzzer's coverage instrumentation on the libraries and the fuzz targets only
# (cmake/MotomuLibrary.cmake, fuzz/CMakeLists.txt).
option(MOTOMU_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(MOTOMU_SANITIZE OR MOTOMU_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(MOTOMU_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOTOMU_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Ceres 2 REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

include(GNUInstallDirs)
# Shipped data (bikes, tyres, estimator configs, suites, scenarios, wetness models, plot
# scripts) is found at run time (core/data_dir.hpp): share/motomu below a parent of the
# binary, else the install location. The build tree gets build/share/motomu -> the source tree.
set(MOTOMU_DATA_SUBDIR "${CMAKE_INSTALL_DATADIR}/motomu")
set(MOTOMU_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/motomu")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${MOTOMU_DATA_SUBDIR} SYMBOLIC)
# The tests read their inputs from the source tree.
set(MOTOMU_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

if(MOTOMU_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# Python module (docs/python.md): Debian's interpreter, not whatever python3 is first on PATH.
if(MOTOMU_BUILD_PYTHON)
  include(python/FindMotomuPython.cmake)
endif()

# The layers, lowest first (docs/architecture.md): each library links only the ones below it,
# so a header of a room it does not link is not on its include path.
include(cmake/MotomuLibrary.cmake)
add_subdirectory(core)
add_subdirectory(tyre)
add_subdirectory(vehicle)
add_subdirectory(estimation)
add_subdirectory(log)
add_subdirectory(wetness)
add_subdirectory(ekf)
add_subdirectory(mhe)
add_subdirectory(wrappers)
add_subdirectory(estimators)
add_subdirectory(simulation)
add_subdirectory(identification)
add_subdirectory(benchmarks)
# The API reference of the public headers (`docs` target, when doxygen is found).
include(cmake/MotomuDocs.cmake)
if(MOTOMU_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MOTOMU_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(MOTOMU_FUZZ)
  add_subdirectory(fuzz)
endif()
include(cmake/MotomuInstall.cmake)
