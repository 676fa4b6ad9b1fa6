# Tyre identification: Magic Formula fits to mu-kappa data, the simplified MF fitted to the full
# MF, FITTED.tir writing. NLopt (Debian's libnlopt-cxx-dev) is linked PRIVATE and never reaches
# a public header.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
file(GLOB MOTOMU_IDENTIFICATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_identification ${MOTOMU_IDENTIFICATION_SOURCES})
add_library(motomu::identification ALIAS motomu_identification)
target_include_directories(motomu_identification
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motomu_identification PUBLIC motomu::models PRIVATE PkgConfig::NLOPT)
