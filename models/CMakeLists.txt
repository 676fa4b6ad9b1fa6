file(GLOB MOTOMU_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_models ${MOTOMU_MODELS_SOURCES})
add_library(motomu::models ALIAS motomu_models)
target_include_directories(motomu_models PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# yaml-cpp and fmt stay PRIVATE: no math header includes them (config.hpp is parsing code,
# reached through motomu::config below).
target_link_libraries(motomu_models PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt ${CMAKE_DL_LIBS})
# The shipped data is found at run time (models/data_dir.hpp): below a parent of the binary
# (share/motomu) or at the install location, never the source path.
target_compile_definitions(motomu_models PRIVATE MOTOMU_DATA_SUBDIR="${MOTOMU_DATA_SUBDIR}"
                                                 MOTOMU_INSTALL_DATA_DIR="${MOTOMU_INSTALL_DATA_DIR}")

# motomu::config -- the parsing API (config.hpp, option_reader.hpp: ConfigMap over yaml-cpp)
# for the code that reads option files; linked PRIVATE by the estimator libraries.
add_library(motomu_config INTERFACE)
add_library(motomu::config ALIAS motomu_config)
target_link_libraries(motomu_config INTERFACE motomu_models yaml-cpp)
