# The engine's version (git describe of the last commit of its code), refreshed at every build.
set(VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/engine_version.cpp)
add_custom_target(engine_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${VERSION_SOURCE} "-DPATHS=engine|common|CMakeLists.txt"
          -DHEADER=version.hpp -DFUNCTION=edmd::engine_version -P ${CMAKE_SOURCE_DIR}/common/version.cmake
  BYPRODUCTS ${VERSION_SOURCE}
  COMMENT "engine version" VERBATIM)

# The correlator's inner sums, one source compiled once per instruction set into its own namespace
# (correlator_kernels.cpp); correlator_dispatch.cpp picks one at run time. All give the same bits.
foreach(isa_flags IN ITEMS "avx512|-mavx512f" "avx2|-mavx2 -mfma" "portable|")
  string(REPLACE "|" ";" isa_flags "${isa_flags}")
  list(GET isa_flags 0 isa)
  list(LENGTH isa_flags has_flags)
  add_library(correlator_kernels_${isa} OBJECT correlator_kernels.cpp)
  target_compile_definitions(correlator_kernels_${isa} PRIVATE KERNEL_ISA=${isa})
  if(has_flags GREATER 1)
    list(GET isa_flags 1 flags)
    separate_arguments(flags)
    target_compile_options(correlator_kernels_${isa} PRIVATE ${flags})
  endif()
  list(APPEND CORRELATOR_KERNELS $<TARGET_OBJECTS:correlator_kernels_${isa}>)
endforeach()

add_library(engine STATIC ${CORRELATOR_KERNELS} correlator_dispatch.cpp
  calendar.cpp channel.cpp channel_start.cpp checkpoint.cpp compressed_start.cpp config.cpp config_file.cpp correlator.cpp crystallisation_watch.cpp initial_state.cpp
  progress.cpp run.cpp run_channel.cpp run_file.cpp simulation.cpp simulation_setup.cpp simulation_observables.cpp simulation_checkpoint.cpp
  neighbour_lists.cpp sheared_boundary.cpp start_file.cpp start_file_h5md.cpp start_file_xyz.cpp ${VERSION_SOURCE})
add_dependencies(engine engine_version_source)
target_include_directories(engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(engine PUBLIC common PkgConfig::GSL PkgConfig::TOMLPP)

add_executable(edsim main.cpp)
target_link_libraries(edsim PRIVATE engine CLI11::CLI11)
