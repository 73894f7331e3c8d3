cmake_minimum_required(VERSION 3.22)
project(edmd_study LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Bit-reproducible arithmetic: no fast-math, no fused multiply-add contraction.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)

add_subdirectory(common)
add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(study)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
