# ctest logger_import_example: the worked example of docs/log_import.md run as documented, on
# copies of examples/logger_import/ in a scratch directory: `motomu import` with both
# descriptions (gear channel; gear inferred from engine speed), `motomu compare` of three
# estimators, and the regeneration of ride.csv from the scenario (motomu simulate +
# make_ride_csv.py), which must equal the shipped file, and whose import must reproduce the
# simulated signals (check_example.py).
# Arguments: MOTOMU (the CLI), SOURCE_DIR, WORK_DIR, PYTHON (with PyYAML).
set(EXAMPLE ${SOURCE_DIR}/examples/logger_import)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
foreach(f ride.csv ride.yaml ride_rpm.yaml bike.yaml)
  file(COPY ${EXAMPLE}/${f} DESTINATION ${WORK_DIR})
endforeach()

set(RUN_COMMAND_ECHO ON)
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)

function(expect text)
  string(FIND "${run_output}" "${text}" at)
  if(at LESS 0)
    message(FATAL_ERROR "expected '${text}' in the output:\n${run_output}")
  endif()
endfunction()

# The documented commands (docs/log_import.md, "Worked example").
run("motomu import (gear channel)" ${MOTOMU} import ride.csv --format ride.yaml -o ride_log.csv)
expect("clutch open 400, neutral 0, wheel too slow 0, no ratio fits 0")
expect("T1         BrkPressF [bar] [bar, brake pressure, 38.72 N m/bar, bike file caliper]")
expect("rear brake T2 -= BrkPressR [bar] [bar], 7.627 N m/bar, ASSUMED caliper")
expect("samples per gear 1: 0, 2: 0, 3: 5651, 4: 1950")
run("motomu import (gear inferred)" ${MOTOMU} import ride.csv --format ride_rpm.yaml
    -o ride_rpm_log.csv)
expect("inferred from EngSpd [rpm] [rpm] / omega2")
expect("clutch open 400, neutral 0, wheel too slow 0, no ratio fits 40")
run("motomu compare" ${MOTOMU} compare ride.csv --format ride.yaml -e ekf,mhe,recommended
    -o compare)
expect("| recommended | two-timescale |")
foreach(f estimates.csv metrics.md)
  if(NOT EXISTS ${WORK_DIR}/compare/${f})
    message(FATAL_ERROR "motomu compare wrote no compare/${f}")
  endif()
endforeach()

# Regenerating ride.csv as documented reproduces the shipped file, and its import the
# simulated signals.
run("motomu simulate" ${MOTOMU} simulate ${EXAMPLE}/scenario.yaml -o sim.csv)
run("make_ride_csv.py" ${PYTHON} ${EXAMPLE}/make_ride_csv.py sim.csv ride_regenerated.csv)
run("check_example.py" ${PYTHON} ${EXAMPLE}/check_example.py sim.csv ride_regenerated.csv
    ride.csv ride_log.csv)
expect("example ok")
