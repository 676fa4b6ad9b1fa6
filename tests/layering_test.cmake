# ctest layering (label `layout`): every #include "motomu/ROOM/..." of a library's headers and
# sources names a room that library may use (the rule table of docs/architecture.md), and no
# public header outside the parsing API and the harness includes a parser or solver. CMake
# refuses most breaches already (a room not linked is not on the include path); this also
# catches a room that is reachable through a link but not allowed, and names the line.
# Arguments: SOURCE_DIR.
cmake_minimum_required(VERSION 3.16)  # policies: empty list fields kept, IN_LIST

# ROOM|FOLDER|rooms its public headers may include|rooms its sources may include in addition
set(rules
    "core|core|core|"
    "tyre|tyre|core tyre|"
    "vehicle|vehicle|core vehicle|"
    "estimation|estimation|core tyre vehicle estimation|"
    "log|log|core estimation log|vehicle"
    "wetness|wetness|core wetness|vehicle"
    "ekf|ekf|core tyre vehicle estimation ekf|"
    "mhe|mhe|core tyre vehicle estimation mhe|"
    "wrappers|wrappers|core tyre vehicle estimation wetness wrappers|"
    "estimators|estimators|core estimation estimators|tyre vehicle wetness ekf mhe wrappers identification"
    "simulation|simulation|core tyre vehicle estimation log wetness simulation|"
    "identification|identification|core tyre vehicle estimation identification|log"
    "harness|benchmarks/harness|core tyre vehicle estimation log wetness simulation estimators harness|ekf mhe wrappers identification")
# What no public header may include: the parsers and solvers, and the parsing API over
# yaml-cpp (config.hpp and the option readers: for */src/ only). Excepted: the parsing API
# itself and the harness, whose headers take YAML nodes.
set(private_includes "yaml-cpp/" "fmt/" "IpIpoptApplication" "IpTNLP" "nlopt" "fftw3" "sndfile"
                     "motomu/core/config.hpp" "motomu/core/option_reader.hpp"
                     "motomu/estimation/estimator_options_reader.hpp")

set(violations "")
set(checked 0)
foreach(rule ${rules})
  string(REPLACE "|" ";" parts "${rule}")
  list(GET parts 0 room)
  list(GET parts 1 folder)
  list(GET parts 2 header_rooms)
  list(GET parts 3 source_extra)
  separate_arguments(header_rooms)
  separate_arguments(source_extra)
  file(GLOB_RECURSE headers ${SOURCE_DIR}/${folder}/include/*.hpp)
  file(GLOB_RECURSE sources ${SOURCE_DIR}/${folder}/src/*.cpp ${SOURCE_DIR}/${folder}/src/*.hpp)
  if(NOT headers)
    message(FATAL_ERROR "layering: no headers in ${folder}/include (rule table out of date?)")
  endif()
  foreach(kind header source)
    if(kind STREQUAL "header")
      set(files ${headers})
      set(allowed ${header_rooms})
    else()
      set(files ${sources})
      set(allowed ${header_rooms} ${source_extra})
    endif()
    foreach(f ${files})
      math(EXPR checked "${checked} + 1")
      file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      foreach(line ${lines})
        if(line MATCHES "\"motomu/([a-z_]+)/")
          set(used ${CMAKE_MATCH_1})
          if(NOT used IN_LIST allowed)
            string(APPEND violations "\n  ${rel}: ${line}  (${room} may not include ${used})")
          endif()
        endif()
        if(kind STREQUAL "header" AND NOT room STREQUAL "harness"
           AND NOT rel MATCHES "(config|option_reader|estimator_options_reader)\\.hpp$")
          foreach(p ${private_includes})
            string(FIND "${line}" "${p}" at)
            if(NOT at EQUAL -1)
              string(APPEND violations "\n  ${rel}: ${line}  (a public header includes ${p})")
            endif()
          endforeach()
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "layering: includes against the rule table:${violations}")
endif()
message(STATUS "layering: ${checked} files follow the rule table")
