# A project outside Sift that uses the installed package: find_package(sift) and the three
# libraries through their exported targets. Built and run by the PackageConsumer test.
cmake_minimum_required(VERSION 3.25)
project(sift_consumer LANGUAGES CXX)
find_package(sift 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sift::fft sift::hht sift::sim)
target_compile_features(consumer PRIVATE cxx_std_20)
# main.cpp checks the installed <sift/version.hpp> against the version find_package found.
target_compile_definitions(consumer PRIVATE SIFT_EXPECTED_VERSION="${sift_VERSION}")
