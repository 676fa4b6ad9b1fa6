# motomu::fusion -- cause + effect: the wetness classifier's road condition as a mu_max prior
# for any friction estimator (FusedEstimator, `type: fused`), and the wetness-signal simulation
# alongside a vehicle run. yaml-cpp stays PRIVATE.
file(GLOB MOTOMU_FUSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(motomu_fusion ${MOTOMU_FUSION_SOURCES})
add_library(motomu::fusion ALIAS motomu_fusion)
target_include_directories(motomu_fusion
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motomu_fusion PUBLIC motomu::models motomu::wetness PRIVATE motomu::config)
