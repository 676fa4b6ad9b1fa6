# Tyre identification: Magic Formula fits to mu-kappa data, the simplified MF fitted to the full
# MF over the points a simulated run visits, FITTED.tir writing. NLopt (Debian's
# libnlopt-cxx-dev) and the simulation are linked PRIVATE and never reach a public header.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
motomu_add_library(identification)
target_link_libraries(motomu_identification PUBLIC motomu::tyre motomu::core
                                            PRIVATE motomu::simulation PkgConfig::NLOPT)
