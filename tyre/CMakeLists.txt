# motomu::tyre -- the Magic Formula tyres (full MF, simplified MF) and the .tir reader.
motomu_add_library(tyre)
target_link_libraries(motomu_tyre PUBLIC motomu::core)
