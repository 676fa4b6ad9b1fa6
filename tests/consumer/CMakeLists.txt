# A program outside the motomu tree, built against an installed motomu (ctest package_consumer,
# tests/package_test.cmake): find_package + the exported targets, nothing else.
cmake_minimum_required(VERSION 3.16)
project(motomu_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(motomu 0.1 REQUIRED)

add_executable(friction_app friction_app.cpp)
# The registry of every estimator; ekf and mhe for their headers (checked to stay parser-free).
target_link_libraries(friction_app PRIVATE motomu::estimators motomu::ekf motomu::mhe)
# The package's data location, for the run that points MOTOMU_DATA_DIR at it.
target_compile_definitions(friction_app PRIVATE PACKAGE_DATA_DIR="${motomu_DATA_DIR}")

# Reading a log from C++ (docs/architecture.md): readLogCsv and importLog, then the shipped EKF.
add_executable(read_log read_log.cpp)
target_link_libraries(read_log PRIVATE motomu::estimators motomu::log)

install(TARGETS friction_app read_log RUNTIME DESTINATION bin)
