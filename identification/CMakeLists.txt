# Tyre identification: Magic Formula fits to mu-kappa data, the simplified MF fitted to the full
# MF over the points a run visits (a log's truth samples) or over a bike's quasi-static loads
# (`simplified_mf: fit`), FITTED.tir writing. NLopt (Debian's libnlopt-cxx-dev) is linked
# PRIVATE and never reaches a public header; the simulation is not linked at all.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
motomu_add_library(identification)
target_link_libraries(motomu_identification PUBLIC motomu::tyre motomu::vehicle motomu::estimation motomu::core
                                            PRIVATE motomu::log PkgConfig::NLOPT)
