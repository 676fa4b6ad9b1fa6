# motomu::wrappers -- estimators around an inner estimator: the fused estimator (the wetness
# classifier's road condition as a mu_max prior, `type: fused`), the aligned estimator and its
# vibration canceller (`type: aligned`). yaml-cpp stays PRIVATE.
motomu_add_library(wrappers)
target_link_libraries(motomu_wrappers PUBLIC motomu::estimation motomu::wetness
                                      PRIVATE motomu::config)
