# Small pieces the engine and the analysis share, knowing nothing of either.
add_library(common STATIC h5file.cpp output_file.cpp sha256.cpp solid_order.cpp)
target_include_directories(common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(common PUBLIC PkgConfig::HDF5 OpenSSL::Crypto)

# The tools' version (edstat, edpreset): the whole source tree, refreshed at every build. A library
# of its own, so that a commit outside the engine never relinks edsim (which would rerun every run).
set(TOOLS_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/tools_version.cpp)
add_custom_target(tools_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${TOOLS_VERSION_SOURCE}
          "-DPATHS=engine|common|analysis|study|CMakeLists.txt" -DHEADER=tools_version.hpp
          -DFUNCTION=common::tools_version -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${TOOLS_VERSION_SOURCE}
  COMMENT "tools version" VERBATIM)
add_library(tools_version STATIC ${TOOLS_VERSION_SOURCE})
add_dependencies(tools_version tools_version_source)
target_include_directories(tools_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
