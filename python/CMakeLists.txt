# The Python module `motomu` (docs/python.md): bindings over the public headers only.
# NO_EXTRAS: no link-time optimisation (the libraries are built without it; saves build time).
pybind11_add_module(motomu_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(motomu_python PROPERTIES OUTPUT_NAME motomu
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The Estimator class needs the estimators only; suites and metrics are the harness's.
target_link_libraries(motomu_python PRIVATE motomu::estimators motomu::harness)
target_compile_definitions(motomu_python PRIVATE MOTOMU_VERSION="${PROJECT_VERSION}")

# Installed into the interpreter's dist-packages below the install prefix
# (/usr/local/lib/python3.X/dist-packages is on Debian's default sys.path).
set(MOTOMU_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Install directory of the Python module, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS motomu_python LIBRARY DESTINATION ${MOTOMU_PYTHON_INSTALL_DIR} COMPONENT python)

if(MOTOMU_BUILD_TESTS)
  # One ctest entry per test file, all run by Debian's interpreter with pytest.
  file(GLOB MOTOMU_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${MOTOMU_PYTHON_TESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python_${test_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python_${test_name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MOTOMU_CLI=$<TARGET_FILE:motomu>;MOTOMU_DATA_DIR=${MOTOMU_DATA_DIR};MPLBACKEND=Agg")
  endforeach()
  # `cmake --install` of the module into a scratch prefix, then `import motomu` from there.
  add_test(NAME python_install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DINSTALL_DIR=${MOTOMU_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake)
endif()
