# motomu::estimators -- the registry of every estimator type motomu ships (ekf/, mhe/,
# wrappers/) and the shipped configs by name: link it to build an estimator from a config.
motomu_add_library(estimators)
target_link_libraries(motomu_estimators PUBLIC motomu::estimation
                                        PRIVATE motomu::config motomu::ekf motomu::mhe motomu::wrappers
                                                motomu::identification)
