# motomu::ekf -- the extended Kalman filters (ekf-paper: mu_max as a parameter; ekf: the joint
# filter with mu_max, stiffness and sensor errors in the state). On the estimation contract
# only: no simulation (CMake refuses its headers here).
motomu_add_library(ekf)
target_link_libraries(motomu_ekf PUBLIC motomu::estimation PRIVATE motomu::config)
