file(GLOB MOTOMU_MHE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_mhe ${MOTOMU_MHE_SOURCES})
add_library(motomu::mhe ALIAS motomu_mhe)
target_include_directories(motomu_mhe PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motomu_mhe PUBLIC motomu::models)
target_link_libraries(motomu_mhe PRIVATE motomu::config PkgConfig::IPOPT)
