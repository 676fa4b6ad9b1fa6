# libFuzzer targets (configured with -DMOTOMU_FUZZ=ON and clang; see docs/reliability.md).
# Each reads one kind of input motomu takes from users; any crash, sanitizer report, non-finite
# Magic Formula output or exception other than motomu::InputError is a finding (each target's
# contract: its file comment and the table in docs/reliability.md).
set(MOTOMU_FUZZ_TARGETS fuzz_tir fuzz_mf fuzz_yaml_config fuzz_log_csv fuzz_signal
    fuzz_log_import fuzz_fit_data fuzz_wetness_model)
foreach(target ${MOTOMU_FUZZ_TARGETS})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/src/${target}.cpp)
  if(target STREQUAL "fuzz_yaml_config")
    # estimator configs (the registry), scenarios, bikes and suites (the harness)
    target_link_libraries(${target} PRIVATE motomu::estimators motomu::harness)
  elseif(target STREQUAL "fuzz_log_csv" OR target STREQUAL "fuzz_log_import")
    target_link_libraries(${target} PRIVATE motomu::log)
  elseif(target STREQUAL "fuzz_signal" OR target STREQUAL "fuzz_wetness_model")
    target_link_libraries(${target} PRIVATE motomu::wetness)
  elseif(target STREQUAL "fuzz_fit_data")
    target_link_libraries(${target} PRIVATE motomu::identification)
  else()
    target_link_libraries(${target} PRIVATE motomu::tyre)
  endif()
  # The coverage instrumentation (the libraries have it too, cmake/MotomuLibrary.cmake).
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE MOTOMU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
