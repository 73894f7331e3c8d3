# The analysis reads run files only: it links the shared HDF5 layer, never the engine.
add_library(analysis STATIC blocks.cpp correlation_tables.cpp crystallisation.cpp delaunay.cpp fit.cpp fit_table.cpp
  fit_window.cpp input_files.cpp order.cpp order_table.cpp parameters_table.cpp run_data.cpp state_point.cpp summary_table.cpp
  table.cpp table_reader.cpp track_analysis.cpp track_table.cpp channel_balance.cpp)
target_include_directories(analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Qhull (Debian's libqhull-dev, the reentrant libqhull_r) triangulates the slabs for the planar bond order.
find_library(QHULL_R qhull_r REQUIRED)
target_link_libraries(analysis PUBLIC common PkgConfig::TOMLPP PkgConfig::GSL ${QHULL_R})

add_executable(edstat main.cpp)
target_link_libraries(edstat PRIVATE analysis tools_version CLI11::CLI11)
