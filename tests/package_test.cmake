# ctest package_consumer: `cmake --install --prefix PREFIX` of the whole build (PREFIX is not the
# configured CMAKE_INSTALL_PREFIX), then programs outside the tree (tests/consumer) found through
# find_package(motomu) and linked to motomu::estimators, and the installed `motomu` CLI run on
# shipped files from another directory. No run but one sets MOTOMU_DATA_DIR: the data is found
# below the install prefix, also by a consumer copied to a directory unrelated to the prefix.
# Arguments: BUILD_DIR, PREFIX, CONFIGURED_PREFIX, SOURCE_DIR, CONSUMER_DIR, CXX, [LAUNCHER].
unset(ENV{MOTOMU_DATA_DIR})
file(REMOVE_RECURSE ${PREFIX})
if(PREFIX STREQUAL CONFIGURED_PREFIX)
  message(FATAL_ERROR "the test prefix must differ from CMAKE_INSTALL_PREFIX (${CONFIGURED_PREFIX})")
endif()

include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)

set(WORK_DIR ${BUILD_DIR})
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
foreach(f lib/cmake/motomu/motomuConfig.cmake lib/cmake/motomu/motomuConfigVersion.cmake
          lib/cmake/motomu/motomuTargets.cmake lib/cmake/motomu/motomu_package_data.cpp
          include/motomu/ekf/friction_ekf.hpp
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
# The same program copied to a directory that neither is nor lies below a prefix (no parent up to
# three levels holds share/motomu), run from WORK_DIR: the data of the package it was built
# against, registered by the package (core/data_dir.hpp), not the configured prefix.
set(moved ${PREFIX}-moved/a/b/c/d)
file(REMOVE_RECURSE ${PREFIX}-moved)
file(MAKE_DIRECTORY ${moved})
file(COPY ${PREFIX}/bin/friction_app DESTINATION ${moved})
run("friction_app copied to ${moved}" ${moved}/friction_app)
if(NOT run_output MATCHES "data ${data_dir}\n" OR NOT run_output MATCHES "ekf mu_max [^\n]* ok"
   OR NOT run_output MATCHES "mhe mu_max [^\n]* ok")
  message(FATAL_ERROR "friction_app copied away from the prefix: expected data ${data_dir} and two ok lines:\n${run_output}")
endif()
# The environment variable still wins: pointed at the package's data from the consumer's build tree.
set(ENV{MOTOMU_DATA_DIR} ${PREFIX}/share/motomu)
run("friction_app with MOTOMU_DATA_DIR" ${consumer_build}/friction_app)
unset(ENV{MOTOMU_DATA_DIR})
if(NOT run_output MATCHES "data ${PREFIX}/share/motomu\n" OR NOT run_output MATCHES "package data ${PREFIX}/share/motomu"
   OR NOT run_output MATCHES "mhe mu_max [^\n]* ok")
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

# Reading a log from C++ (tests/consumer/read_log.cpp), the moved copy from WORK_DIR: the
# simulated log with readLogCsv, a logger CSV with its description with importLog, and a
# malformed log refused with exit 2 naming file and line.
file(COPY ${PREFIX}/bin/read_log DESTINATION ${moved})
run("read_log log.csv" ${moved}/read_log log.csv)
if(NOT run_output MATCHES "[0-9]+ samples with truth, last mu_max [0-9.]+ [+]- [0-9.]+ [(]ok[)]")
  message(FATAL_ERROR "read_log log.csv: ${run_output}")
endif()
message(STATUS "read_log: ${run_output}")
run("read_log ride.csv ride.yaml" ${moved}/read_log ${CONSUMER_DIR}/ride.csv ${CONSUMER_DIR}/ride.yaml)
if(NOT run_output MATCHES "imported 200 rows, 0.995 s\n200 samples, last mu_max [0-9.]+ [+]- [0-9.]+ [(]ok[)]")
  message(FATAL_ERROR "read_log ride.csv ride.yaml: ${run_output}")
endif()
message(STATUS "read_log: ${run_output}")
file(WRITE ${WORK_DIR}/bad.csv "t,T1,T2,ax,omega1,omega2\n0,0,0,0,66,66\n0.01,0,x,0,66,66\n")
execute_process(COMMAND ${moved}/read_log bad.csv WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "bad.csv:3")
  message(FATAL_ERROR "read_log bad.csv: exit ${rc}, expected 2 naming bad.csv:3: ${err}")
endif()

# The docs show read_log.cpp's code between its `docs:begin` and `docs:end` lines verbatim.
file(READ ${CONSUMER_DIR}/read_log.cpp source)
string(REGEX MATCH "// docs:begin\n(.*)\n *// docs:end" _ "${source}")
string(REPLACE "\n    " "\n" code "\n${CMAKE_MATCH_1}")
string(SUBSTRING "${code}" 1 -1 code)
file(READ ${SOURCE_DIR}/docs/architecture.md doc)
string(FIND "${doc}" "${code}" at)
if(at LESS 0 OR code STREQUAL "")
  message(FATAL_ERROR "docs/architecture.md does not show tests/consumer/read_log.cpp's code:\n${code}")
endif()
