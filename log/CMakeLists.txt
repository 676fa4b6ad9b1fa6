# motomu::log -- measurement logs: CSV of samples (with optional truth and road-condition
# columns) and the import of other loggers' formats. Needs the Sample, not the simulation.
motomu_add_library(log)
target_link_libraries(motomu_log PUBLIC motomu::estimation PRIVATE motomu::config fmt::fmt)
