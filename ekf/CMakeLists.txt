file(GLOB MOTOMU_EKF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_ekf ${MOTOMU_EKF_SOURCES})
add_library(motomu::ekf ALIAS motomu_ekf)
target_include_directories(motomu_ekf PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motomu_ekf PUBLIC motomu::models PRIVATE motomu::config)
