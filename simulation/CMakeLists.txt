# motomu::simulation -- the plant (full MF tyres, planar dynamics), the road (grade, surfaces),
# the sensors, manoeuvres, scenarios, the simulation of a run with its log and truth, and the
# wetness sensor beside a run (road_signal.hpp).
motomu_add_library(simulation)
target_link_libraries(motomu_simulation PUBLIC motomu::log motomu::wetness motomu::estimation
                                        PRIVATE motomu::config fmt::fmt)
