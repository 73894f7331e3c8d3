# The engine's version (git describe of the last commit of its code), refreshed at every build.
set(VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/engine_version.cpp)
add_custom_target(engine_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${VERSION_SOURCE} "-DPATHS=engine|common|CMakeLists.txt"
          -DHEADER=version.hpp -DFUNCTION=edmd::engine_version -P ${CMAKE_SOURCE_DIR}/common/version.cmake
  BYPRODUCTS ${VERSION_SOURCE}
  COMMENT "engine version" VERBATIM)

add_library(engine STATIC
  calendar.cpp checkpoint.cpp compressed_start.cpp config.cpp correlator.cpp crystallisation_watch.cpp initial_state.cpp oracle.cpp
  progress.cpp run.cpp run_file.cpp simulation.cpp start_file.cpp start_file_h5md.cpp start_file_xyz.cpp ${VERSION_SOURCE})
add_dependencies(engine engine_version_source)
target_include_directories(engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(engine PUBLIC common PkgConfig::GSL PkgConfig::TOMLPP)

add_executable(edsim main.cpp)
target_link_libraries(edsim PRIVATE engine CLI11::CLI11)
