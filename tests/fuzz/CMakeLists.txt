# libFuzzer targets for the readers (clang only: configure with the `fuzz` preset).
# They compile the reader sources directly, so that only the I/O code is instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SIFT_BUILD_FUZZERS needs clang++ (use: cmake --preset fuzz)")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt 9 REQUIRED)
set(io ${PROJECT_SOURCE_DIR}/cli/src/io)
add_library(sift_io_fuzz STATIC ${io}/csv_reader.cpp ${io}/audio_reader.cpp ${io}/npy.cpp
                                ${io}/signal.cpp ${io}/paths.cpp)
target_include_directories(sift_io_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/cli/src)
target_link_libraries(sift_io_fuzz PUBLIC fmt::fmt nlohmann_json::nlohmann_json PkgConfig::SNDFILE)
foreach(name csv audio npy)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE sift_io_fuzz)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
