# ctest package_consumer: `cmake --install` of the whole build into PREFIX, then a program outside
# the tree (tests/consumer) found through find_package(motomu) and linked to motomu::estimators,
# and the installed `motomu` CLI run on shipped files from another directory.
# Neither run sets MOTOMU_DATA_DIR: the data is found below the install prefix.
# Arguments: BUILD_DIR, PREFIX, SOURCE_DIR, CONSUMER_DIR, CXX, [LAUNCHER].
unset(ENV{MOTOMU_DATA_DIR})
file(REMOVE_RECURSE ${PREFIX})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()

set(WORK_DIR ${BUILD_DIR})
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
foreach(f lib/cmake/motomu/motomuConfig.cmake lib/cmake/motomu/motomuConfigVersion.cmake
          lib/cmake/motomu/motomuTargets.cmake include/motomu/ekf/friction_ekf.hpp
          include/motomu/core/data_dir.hpp include/motomu/simulation/plant.hpp bin/motomu
          share/motomu/benchmarks/estimators/ekf.yaml share/motomu/benchmarks/suites/smoke.yaml
          share/motomu/data/tyres/rear_180_55_ZR17.tir share/motomu/data/wetness/fender.yaml
          share/motomu/scripts/plot_estimates.gp share/motomu/scripts/plot_compare.gp
          share/motomu/scripts/figure_terminal.gp)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
# The source path is not compiled into what was installed.
file(STRINGS ${PREFIX}/bin/motomu hits REGEX "${SOURCE_DIR}")
if(hits)
  message(FATAL_ERROR "bin/motomu names the source tree: ${hits}")
endif()

# The consumer: configured against PREFIX only, built, installed into PREFIX/bin.
set(consumer_build ${PREFIX}-consumer)
file(REMOVE_RECURSE ${consumer_build})
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("consumer configure" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} ${launcher}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_INSTALL_PREFIX=${PREFIX})
run("consumer build" ${CMAKE_COMMAND} --build ${consumer_build})
run("consumer install" ${CMAKE_COMMAND} --install ${consumer_build})

# Run from a directory that is neither the source, the build nor the prefix.
set(WORK_DIR ${PREFIX}-cwd)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run("installed friction_app" ${PREFIX}/bin/friction_app)
message(STATUS "${run_output}")
file(REAL_PATH ${PREFIX}/share/motomu data_dir)
if(NOT run_output MATCHES "data ${data_dir}\n" OR NOT run_output MATCHES "ekf mu_max [^\n]* ok"
   OR NOT run_output MATCHES "mhe mu_max [^\n]* ok")
  message(FATAL_ERROR "friction_app: expected data ${data_dir} and two ok lines")
endif()
# The same program outside the prefix, pointed at the package's data by the environment.
set(ENV{MOTOMU_DATA_DIR} ${PREFIX}/share/motomu)
run("friction_app with MOTOMU_DATA_DIR" ${consumer_build}/friction_app)
unset(ENV{MOTOMU_DATA_DIR})
if(NOT run_output MATCHES "package data ${PREFIX}/share/motomu" OR NOT run_output MATCHES "mhe mu_max [^\n]* ok")
  message(FATAL_ERROR "friction_app from its build tree: ${run_output}")
endif()

# The installed CLI on a shipped scenario and a shipped estimator name, from WORK_DIR.
run("motomu simulate" ${PREFIX}/bin/motomu simulate
    ${PREFIX}/share/motomu/benchmarks/scenarios/paper_sawtooth.yaml --out log.csv)
run("motomu estimate" ${PREFIX}/bin/motomu estimate --log log.csv --estimator ekf --out est.csv)
file(STRINGS ${WORK_DIR}/est.csv rows)
list(LENGTH rows n)
if(n LESS 100)
  message(FATAL_ERROR "motomu estimate wrote ${n} rows to est.csv")
endif()
message(STATUS "installed CLI: ${n} estimate rows")
