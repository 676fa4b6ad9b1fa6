# motomu::core -- shared infrastructure: errors, the data directory, config parsing (ConfigMap
# over yaml-cpp), option tables and their reader, the CSV reader, autodiff and integration
# helpers. yaml-cpp stays PRIVATE: only config.hpp includes it, reached through motomu::config.
motomu_add_library(core)
target_link_libraries(motomu_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
# The shipped data is found at run time (core/data_dir.hpp): below a parent of the binary
# (share/motomu) or at the install location, never the source path.
target_compile_definitions(motomu_core PRIVATE MOTOMU_DATA_SUBDIR="${MOTOMU_DATA_SUBDIR}"
                                               MOTOMU_INSTALL_DATA_DIR="${MOTOMU_INSTALL_DATA_DIR}")

# motomu::config -- the parsing API (config.hpp, option_reader.hpp: ConfigMap over yaml-cpp)
# for the code that reads option files; linked PRIVATE by the libraries that parse.
add_library(motomu_config INTERFACE)
add_library(motomu::config ALIAS motomu_config)
set_target_properties(motomu_config PROPERTIES EXPORT_NAME config)
target_link_libraries(motomu_config INTERFACE motomu_core yaml-cpp)
set_property(GLOBAL APPEND PROPERTY MOTOMU_LIBRARIES motomu_config)
