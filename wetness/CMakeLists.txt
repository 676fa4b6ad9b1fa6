# motomu::wetness -- piezo wetness-sensor signal model, Welch spectra, road-wetness classifier.
# FFTW3 and libsndfile stay PRIVATE (no public header includes them).
motomu_add_library(wetness)
target_link_libraries(motomu_wetness PUBLIC motomu::core
                                     PRIVATE motomu::vehicle PkgConfig::FFTW3 PkgConfig::SNDFILE
                                             motomu::config fmt::fmt)
