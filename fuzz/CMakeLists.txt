# libFuzzer targets (configured with -DMOTOMU_FUZZ=ON and clang; see docs/reliability.md).
# Each reads one kind of input motomu takes from users; any crash, sanitizer report, non-finite
# Magic Formula output or exception other than motomu::InputError is a finding.
foreach(target fuzz_tir fuzz_mf fuzz_yaml_config fuzz_log_csv)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/src/${target}.cpp)
  if(target STREQUAL "fuzz_yaml_config")
    # estimator configs (the registry), scenarios, bikes and suites (the harness)
    target_link_libraries(${target} PRIVATE motomu::estimators motomu::harness)
  elseif(target STREQUAL "fuzz_log_csv")
    target_link_libraries(${target} PRIVATE motomu::log)
  else()
    target_link_libraries(${target} PRIVATE motomu::tyre)
  endif()
  # The coverage instrumentation (the libraries have it too, cmake/MotomuLibrary.cmake).
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE MOTOMU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
