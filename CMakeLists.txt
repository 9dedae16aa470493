# SPDX-License-Identifier: GPL-2.0-or-later
# Sift: time-frequency analysis of vibration signals (EMD/HHT, STFT) and a torsional powertrain simulator.
cmake_minimum_required(VERSION 3.25)
project(sift VERSION 0.1.0 DESCRIPTION "EMD/HHT and STFT toolkit with a powertrain simulator"
        LANGUAGES CXX)

# Options default on only when Sift is the top-level project (fmt's pattern).
option(SIFT_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(SIFT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(SIFT_BUILD_SAMPLES "Build the sample programs in samples/" ${PROJECT_IS_TOP_LEVEL})
option(SIFT_BUILD_CLI "Build the sift command-line program" ${PROJECT_IS_TOP_LEVEL})
option(SIFT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(SIFT_WERROR "Treat compiler warnings as errors" OFF)
option(SIFT_INSTALL "Generate install and export rules" ${PROJECT_IS_TOP_LEVEL})
option(SIFT_CCACHE "Compile through ccache when it is installed" ${PROJECT_IS_TOP_LEVEL})
# The Python package (python/): AUTO builds it when the CLI is built and pybind11 and the
# Python development files are found; ON requires them; OFF skips it.
set(SIFT_BUILD_PYTHON AUTO CACHE STRING "Build the Python package sift (AUTO, ON, OFF)")
set_property(CACHE SIFT_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

# ccache keeps its cache outside the build tree (~/.cache/ccache), so that a fresh clone (CI)
# recompiles only what changed since the last build of any clone.
if(SIFT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(SIFT_CCACHE_PROGRAM ccache)
  if(SIFT_CCACHE_PROGRAM)
    # base_dir and no hash of the working directory: two clones in different folders share hits.
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                    CCACHE_NOHASHDIR=1 ${SIFT_CCACHE_PROGRAM})
  endif()
endif()

# ON because Debian's SUNDIALS is built at -O0: sim hands CVODE Sift's own vector operations,
# dense LU and dense output (sim/src/cvode/). OFF: SUNDIALS' own throughout, for an optimised
# SUNDIALS (preset plain-sundials, `make plain-sundials`).
option(SIFT_CVODE_WORKAROUNDS "Sift's vector ops, dense LU and dense output for a -O0 SUNDIALS" ON)

# Only as the top-level project: a parent project's build type is the parent's to choose.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)  # cmake/FindFFTW3.cmake (pkg-config); FFTW's own CMake package is broken
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense)
find_package(OpenMP REQUIRED COMPONENTS CXX)

include(warnings)  # sift_target_warnings()

add_subdirectory(fft)
add_subdirectory(hht)
add_subdirectory(sim)

# <sift/version.hpp>, generated from project(VERSION): reachable through every library.
set(SIFT_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${SIFT_GENERATED_INCLUDE_DIR}/sift/version.hpp @ONLY)
foreach(lib sift_fft sift_hht sift_sim)
  target_include_directories(${lib} PUBLIC $<BUILD_INTERFACE:${SIFT_GENERATED_INCLUDE_DIR}>
                                           $<INSTALL_INTERFACE:include>)
endforeach()

if(SIFT_BUILD_CLI)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
  find_package(CLI11 2.1 REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(fmt 9 REQUIRED)
  add_subdirectory(cli)
endif()

if(SIFT_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()

if(NOT SIFT_BUILD_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
endif()

if(SIFT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(SIFT_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(SIFT_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS sift_fft sift_hht sift_sim EXPORT siftTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(module fft hht sim)
    install(DIRECTORY ${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()
  install(FILES ${SIFT_GENERATED_INCLUDE_DIR}/sift/version.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sift)
  install(EXPORT siftTargets NAMESPACE sift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
  export(EXPORT siftTargets NAMESPACE sift:: FILE ${PROJECT_BINARY_DIR}/siftTargets.cmake)
  configure_package_config_file(cmake/siftConfig.cmake.in ${PROJECT_BINARY_DIR}/siftConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/siftConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/siftConfig.cmake ${PROJECT_BINARY_DIR}/siftConfigVersion.cmake
                cmake/FindFFTW3.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
endif()
