# motomu::mhe -- the moving-horizon estimator and the full-information reference over Ipopt.
# On the estimation contract only: no simulation. Ipopt stays PRIVATE.
motomu_add_library(mhe)
target_link_libraries(motomu_mhe PUBLIC motomu::estimation PRIVATE motomu::config PkgConfig::IPOPT)
