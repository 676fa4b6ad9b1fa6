# motomu_add_library(NAME [DIR dir]): the library motomu_NAME (alias motomu::NAME, exported as
# motomu::NAME) from DIR/src/*.cpp with the public headers DIR/include/motomu/NAME/ (DIR
# defaults to the current directory). Every library is registered for the install
# (cmake/MotomuInstall.cmake) and for the layering check (tests/layering_test.cmake).
# In a fuzz build the libraries carry the fuzzer's coverage instrumentation; the test, CLI and
# benchmark executables do not (they are not fuzzed).
function(motomu_add_library name)
  cmake_parse_arguments(ARG "" "DIR" "" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${ARG_DIR}/src/*.cpp)
  add_library(motomu_${name} ${sources})
  add_library(motomu::${name} ALIAS motomu_${name})
  target_include_directories(motomu_${name} PUBLIC $<BUILD_INTERFACE:${ARG_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(motomu_${name} PROPERTIES EXPORT_NAME ${name})
  if(MOTOMU_FUZZ)
    target_compile_options(motomu_${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  set_property(GLOBAL APPEND PROPERTY MOTOMU_LIBRARIES motomu_${name})
  set_property(GLOBAL APPEND PROPERTY MOTOMU_HEADER_DIRS ${ARG_DIR}/include)
endfunction()
