# Installs the Python module and the shipped data into PREFIX and imports the module from there
# (ctest python_install); the module finds the data below PREFIX (share/motomu), not in the
# source tree.
unset(ENV{MOTOMU_DATA_DIR})
file(REMOVE_RECURSE ${PREFIX})
foreach(component python data)
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --component ${component}
                          --prefix ${PREFIX} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install --component ${component} failed: ${rc}")
  endif()
endforeach()
set(ENV{PYTHONPATH} ${PREFIX}/${INSTALL_DIR})
execute_process(
  COMMAND ${PYTHON} -c "import motomu, os; p = motomu.__file__; print(p); assert p.startswith(os.environ['PYTHONPATH']); d = os.path.realpath(motomu.data_path('')); print(d); assert d.startswith(os.path.realpath(os.environ['PYTHONPATH'] + '/../../..')); print(motomu.Estimator.shipped('ekf').type)"
  WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "ekf")
  message(FATAL_ERROR "import motomu from ${PREFIX}/${INSTALL_DIR} failed")
endif()
