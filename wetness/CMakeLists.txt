# motomu::wetness -- piezo wetness-sensor signal model, Welch spectra, road-wetness classifier.
# FFTW3 and libsndfile stay PRIVATE (no public header includes them).
file(GLOB MOTOMU_WETNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_wetness ${MOTOMU_WETNESS_SOURCES})
add_library(motomu::wetness ALIAS motomu_wetness)
target_include_directories(motomu_wetness
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motomu_wetness PUBLIC motomu::models
                                     PRIVATE PkgConfig::FFTW3 PkgConfig::SNDFILE motomu::config fmt::fmt)
