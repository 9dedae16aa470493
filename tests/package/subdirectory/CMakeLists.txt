# A project that builds Sift from source as part of itself: add_subdirectory() of the Sift tree
# with everything but the three libraries switched off, then the same program as the
# find_package consumer (../consumer/main.cpp). Built and run by the PackageSubdirectory test.
#   cmake -S tests/package/subdirectory -B <dir> -DSIFT_SOURCE_DIR=<Sift source tree>
cmake_minimum_required(VERSION 3.25)
project(sift_subdirectory_consumer LANGUAGES CXX)
if(NOT SIFT_SOURCE_DIR)
  message(FATAL_ERROR "pass -DSIFT_SOURCE_DIR=<Sift source tree>")
endif()
set(SIFT_BUILD_TESTS OFF)
set(SIFT_BUILD_CLI OFF)
set(SIFT_BUILD_BENCHMARKS OFF)
set(SIFT_BUILD_SAMPLES OFF)
add_subdirectory(${SIFT_SOURCE_DIR} sift)
get_directory_property(sift_version DIRECTORY ${SIFT_SOURCE_DIR} DEFINITION PROJECT_VERSION)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/main.cpp)
target_link_libraries(consumer PRIVATE sift::fft sift::hht sift::sim)
target_compile_features(consumer PRIVATE cxx_std_20)
target_compile_definitions(consumer PRIVATE SIFT_EXPECTED_VERSION="${sift_version}")
