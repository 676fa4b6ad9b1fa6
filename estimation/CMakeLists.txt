# motomu::estimation -- the estimator contract (Sample, Estimate, Estimator), the factory and
# registry type, the shared options and the friction model every estimator is built on. It
# does not link the simulation: an estimator cannot see the plant or the truth.
motomu_add_library(estimation)
target_link_libraries(motomu_estimation PUBLIC motomu::tyre motomu::vehicle motomu::core
                                        PRIVATE motomu::config)
