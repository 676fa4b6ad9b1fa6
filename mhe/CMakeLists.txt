# motomu::mhe -- the moving-horizon estimator and the full-information reference over Ipopt
# or Ceres. On the estimation contract only: no simulation. Ipopt and Ceres stay PRIVATE.
motomu_add_library(mhe)
target_link_libraries(motomu_mhe PUBLIC motomu::estimation PRIVATE motomu::config PkgConfig::IPOPT Ceres::ceres)
