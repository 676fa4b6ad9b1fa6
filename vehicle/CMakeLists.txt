# motomu::vehicle -- the motorcycle: parameters, loads, slip, planar dynamics; the bike reader.
motomu_add_library(vehicle)
target_link_libraries(motomu_vehicle PUBLIC motomu::core PRIVATE motomu::config)
