# The analysis reads run files only: it links the shared HDF5 layer, never the engine.
add_library(analysis STATIC blocks.cpp crystallisation.cpp fit.cpp input_files.cpp order.cpp reductions.cpp run_data.cpp state_point.cpp table.cpp
  table_reader.cpp)
target_include_directories(analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(analysis PUBLIC common PkgConfig::TOMLPP PkgConfig::GSL)

add_executable(edstat main.cpp)
target_link_libraries(edstat PRIVATE analysis tools_version CLI11::CLI11)
