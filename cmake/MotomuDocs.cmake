# The API reference (docs/architecture.md, "API reference"): Doxygen over every library's public
# headers (include/motomu/**/*.hpp; the MOTOMU_HEADER_DIRS of cmake/MotomuLibrary.cmake), HTML in
# build/docs/api/html. `cmake --build build --target docs` fails on any Doxygen warning; the
# target exists only when doxygen is found (scripts/setup.sh installs it). ctest `api_docs`
# builds it, and says it was skipped, loudly, without doxygen.
find_package(Doxygen QUIET)
get_property(MOTOMU_API_HEADER_DIRS GLOBAL PROPERTY MOTOMU_HEADER_DIRS)
if(DOXYGEN_FOUND)
  set(MOTOMU_API_DOCS_DIR ${PROJECT_BINARY_DIR}/docs/api)
  set(quoted ${MOTOMU_API_HEADER_DIRS})
  list(TRANSFORM quoted PREPEND "\"")
  list(TRANSFORM quoted APPEND "\"")
  list(JOIN quoted " " MOTOMU_API_DOCS_INPUT)
  configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  set(headers "")
  foreach(dir ${MOTOMU_API_HEADER_DIRS})
    file(GLOB_RECURSE dir_headers CONFIGURE_DEPENDS ${dir}/motomu/*.hpp)
    list(APPEND headers ${dir_headers})
  endforeach()
  # A stamp written only when doxygen succeeds: a header with a warning is checked again on
  # every build until fixed; an unchanged tree costs nothing.
  set(stamp ${MOTOMU_API_DOCS_DIR}/doxygen.stamp)
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -E remove -f ${stamp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MOTOMU_API_DOCS_DIR}
    COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/docs/Doxyfile
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${headers} ${PROJECT_BINARY_DIR}/docs/Doxyfile
    COMMENT "Doxygen: API reference of the public headers (warnings are errors)"
    VERBATIM)
  add_custom_target(docs DEPENDS ${stamp})
endif()

if(MOTOMU_BUILD_TESTS)
  if(DOXYGEN_FOUND)
    add_test(NAME api_docs COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target docs)
  else()
    add_test(NAME api_docs COMMAND ${CMAKE_COMMAND} -E echo
             "api_docs SKIPPED: doxygen not found, the API reference is not checked (scripts/setup.sh installs it)")
    set_tests_properties(api_docs PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
  endif()
  set_tests_properties(api_docs PROPERTIES LABELS docs)
endif()
