# `cmake --install`: libraries, public headers and the exported CMake package (component
# development), the `motomu` CLI (runtime) and the shipped data (data) in the GNUInstallDirs
# places; the Python module installs itself (python/CMakeLists.txt, component python).
#   find_package(motomu 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE motomu::ekf)
include(CMakePackageConfigHelpers)

# Every library of cmake/MotomuLibrary.cmake (core, config, tyre, vehicle, estimation, log,
# wetness, ekf, mhe, wrappers, estimators, simulation, identification, harness) with its
# headers: include/motomu/<room>/.
get_property(MOTOMU_EXPORTED_TARGETS GLOBAL PROPERTY MOTOMU_LIBRARIES)
get_property(MOTOMU_HEADER_DIRS GLOBAL PROPERTY MOTOMU_HEADER_DIRS)
install(TARGETS ${MOTOMU_EXPORTED_TARGETS} EXPORT motomuTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
foreach(dir ${MOTOMU_HEADER_DIRS})
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

install(TARGETS motomu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The shipped data keeps the source layout below share/motomu (configs refer to each other by
# relative paths; core/data_dir.hpp finds the root).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${MOTOMU_DATA_SUBDIR}/data
        COMPONENT data)
foreach(dir estimators suites scenarios wetness)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/benchmarks/${dir}/
          DESTINATION ${MOTOMU_DATA_SUBDIR}/benchmarks/${dir} COMPONENT data)
endforeach()
file(GLOB MOTOMU_PLOT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot_*.gp
     ${PROJECT_SOURCE_DIR}/scripts/figure_terminal.gp)
install(FILES ${MOTOMU_PLOT_SCRIPTS} DESTINATION ${MOTOMU_DATA_SUBDIR}/scripts COMPONENT data)

# The package: targets (namespace motomu::), config, version.
set(MOTOMU_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/motomu)
install(EXPORT motomuTargets NAMESPACE motomu:: DESTINATION ${MOTOMU_CMAKE_INSTALL_DIR}
        COMPONENT development)
get_target_property(MOTOMU_CORE_TYPE motomu_core TYPE)
if(MOTOMU_CORE_TYPE STREQUAL "STATIC_LIBRARY")
  set(MOTOMU_STATIC_LIBRARIES ON)
else()
  set(MOTOMU_STATIC_LIBRARIES OFF)
endif()
# The exported names (motomu::NAME), for the config's data registration on every target.
list(TRANSFORM MOTOMU_EXPORTED_TARGETS REPLACE "^motomu_" "" OUTPUT_VARIABLE MOTOMU_EXPORT_NAMES)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/motomuConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/motomuConfig.cmake
                              INSTALL_DESTINATION ${MOTOMU_CMAKE_INSTALL_DIR}
                              PATH_VARS MOTOMU_DATA_SUBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motomuConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
# The source every consumer compiles to register the package's data (motomuConfig.cmake).
install(FILES ${PROJECT_BINARY_DIR}/motomuConfig.cmake ${PROJECT_BINARY_DIR}/motomuConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/motomu_package_data.cpp
        DESTINATION ${MOTOMU_CMAKE_INSTALL_DIR} COMPONENT development)
