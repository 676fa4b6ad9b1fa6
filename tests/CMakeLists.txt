#One test executable per component folder : tests / < component>/*.cpp, linked to motomu::<component>
# and to the test-support library of tests/common (docs/architecture.md, "Tests").
include(GoogleTest)

# motomu_test_support (STATIC, compiled once, linked into every test executable): per-test
# temporary directories and file writers, the CLI runner, the default estimator models, the
# estimator-conformance fixture and its helpers, the shared FD checker (headers).
add_library(motomu_test_support STATIC
  common/temp_files.cpp
  common/cli_runner.cpp
  common/default_model.cpp
  common/estimator_conformance.cpp)
target_include_directories(motomu_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(motomu_test_support PUBLIC motomu::simulation motomu::config fmt::fmt
                                                 GTest::gtest)
target_compile_definitions(motomu_test_support PUBLIC
  MOTOMU_DATA_DIR="${MOTOMU_DATA_DIR}"
  MOTOMU_SHARED_TYRES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/tyres"
  MOTOMU_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MOTOMU_CLI="$<TARGET_FILE:motomu>")

# The conformance TEST_Ps (an object library: every test in it is linked, none dropped by the
# linker), only in the executables that instantiate EstimatorConformance. Without the
# GTEST_ALLOW_UNINSTANTIATED escape, TEST_Ps never instantiated and an instantiation without
# TEST_Ps are both failing GoogleTestVerification tests.
add_library(motomu_test_conformance OBJECT common/estimator_conformance_tests.cpp)
target_link_libraries(motomu_test_conformance PUBLIC motomu_test_support)
set(MOTOMU_CONFORMANCE_TESTS ekf mhe wrappers)

foreach(component core tyre log simulation wetness ekf mhe wrappers identification harness)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/*.cpp)
  if(sources)
    add_executable(test_${component} ${sources})
    target_link_libraries(test_${component} PRIVATE motomu::${component} motomu_test_support
                                                    GTest::gtest_main)
    if(component IN_LIST MOTOMU_CONFORMANCE_TESTS)
      target_link_libraries(test_${component} PRIVATE motomu_test_conformance)
    endif()
    add_dependencies(test_${component} motomu)
    # The test list is read when ctest runs, not after every link.
    gtest_discover_tests(test_${component} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  endif()
endforeach()

# The wetness tests cross-check the Welch estimate against scipy with Debian's python3
# (python3-numpy, python3-scipy); pyenv's python3 on PATH does not see those packages.
if(TARGET test_wetness)
  find_program(MOTOMU_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  target_compile_definitions(test_wetness PRIVATE MOTOMU_SYSTEM_PYTHON="${MOTOMU_SYSTEM_PYTHON}")
endif()

# The EKF tests run it inside the wrappers; the wrappers' tests wrap the shipped EKF
# (conformance of a fused ekf); the harness tests build estimators from the registry.
target_link_libraries(test_ekf PRIVATE motomu::wrappers)
target_link_libraries(test_wrappers PRIVATE motomu::ekf)
target_link_libraries(test_harness PRIVATE motomu::estimators)

# The two-timescale tests wrap the shipped joint EKF as the fast estimator.
if(TARGET test_mhe)
  target_link_libraries(test_mhe PRIVATE motomu::ekf)
endif()

# `cmake --install` into a scratch prefix, then a program outside the tree built against the
# installed package and the installed CLI (tests/package_test.cmake; label `package`). Not in
# sanitizer/fuzz builds: their instrumented libraries need the sanitizer flags on the consumer.
if(NOT MOTOMU_SANITIZE AND NOT MOTOMU_FUZZ)
  add_test(NAME package_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/package-test/prefix
                   -DCONFIGURED_PREFIX=${CMAKE_INSTALL_PREFIX}
                   -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 600)
endif()

# The layering rule table (docs/architecture.md): which room's headers each library includes.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                               -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
set_tests_properties(layering PROPERTIES LABELS layout)

# `motomu submit` end to end on a real single-node Slurm cluster (munged, slurmctld, slurmd on
# localhost) that scripts/slurm_local.sh starts for the test program and stops afterwards
# (label slurm; docs/cli.md, "Slurm: submit, status"). The script exits 77 with a banner when
# no cluster can run here (a program missing, no root, container restrictions): ctest reports
# that as SKIPPED, never as passed. Not in sanitizer/fuzz builds (the plain build covers it).
if(NOT MOTOMU_SANITIZE AND NOT MOTOMU_FUZZ)
  add_executable(test_slurm slurm/test_slurm_submit.cpp)
  target_link_libraries(test_slurm PRIVATE motomu::harness motomu_test_support GTest::gtest_main)
  add_dependencies(test_slurm motomu)
  add_test(NAME slurm_submit_end_to_end
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/slurm_local.sh $<TARGET_FILE:test_slurm>)
  set_tests_properties(slurm_submit_end_to_end PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
                                                          TIMEOUT 900)
endif()

# The logger-import example of docs/log_import.md (examples/logger_import/), run as documented;
# Debian's python3 has PyYAML (make_ride_csv.py reads the example's bike file).
find_program(MOTOMU_EXAMPLE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME logger_import_example
         COMMAND ${CMAKE_COMMAND} -DMOTOMU=$<TARGET_FILE:motomu> -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/logger-import-example
                 -DPYTHON=${MOTOMU_EXAMPLE_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/logger_example_test.cmake)
set_tests_properties(logger_import_example PROPERTIES LABELS example TIMEOUT 300)
