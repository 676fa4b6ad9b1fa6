# Harness library (suite config, runner, metrics, exporters, figures): the top layer, above
# the estimators and the simulation.
motomu_add_library(harness DIR ${CMAKE_CURRENT_SOURCE_DIR}/harness)
# The harness is the config layer: its headers take YAML nodes (suite, tuning) and JSON results.
target_link_libraries(motomu_harness PUBLIC motomu::estimators motomu::simulation motomu::config
                                     nlohmann_json::nlohmann_json
                                     PRIVATE motomu::wrappers motomu::identification fmt::fmt)
# The tuner's search runs through identification's NLopt adapter: NLopt is linked there only.

# The motomu CLI: one cmd_*.cpp per subcommand.
file(GLOB MOTOMU_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(motomu ${MOTOMU_CLI_SOURCES})
target_link_libraries(motomu PRIVATE motomu::harness motomu::wrappers motomu::wetness
                                     motomu::identification CLI11::CLI11 fmt::fmt)
# `motomu --version`: the project version and the commit at configure time ("-dirty" with
# uncommitted changes; "unknown" outside a git checkout). Re-run cmake to refresh it.
find_package(Git QUIET)
set(MOTOMU_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE motomu_git_describe
                  RESULT_VARIABLE motomu_git_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(motomu_git_result EQUAL 0 AND motomu_git_describe)
    set(MOTOMU_GIT_COMMIT "${motomu_git_describe}")
  endif()
endif()
target_compile_definitions(motomu PRIVATE MOTOMU_VERSION="${PROJECT_VERSION}"
                                          MOTOMU_GIT_COMMIT="${MOTOMU_GIT_COMMIT}")

if(MOTOMU_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB MOTOMU_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
  foreach(src ${MOTOMU_MICRO_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE motomu::harness motomu::ekf motomu::mhe motomu::wrappers
                                          motomu::wetness motomu::identification benchmark::benchmark)
  endforeach()
endif()

# Offline experiments (benchmarks/experiments/*.cpp; not run by ctest or the main job).
file(GLOB MOTOMU_EXPERIMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/experiments/*.cpp)
foreach(src ${MOTOMU_EXPERIMENT_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(experiment_${name} ${src})
  target_link_libraries(experiment_${name} PRIVATE motomu::harness motomu::ekf motomu::mhe
                                                    motomu::identification)
endforeach()
