# libFuzzer targets for the readers (clang only: configure with the `fuzz` preset, which
# instruments everything it builds; `make fuzz` builds only these targets and sift::io).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SIFT_BUILD_FUZZERS needs clang++ (use: cmake --preset fuzz)")
endif()
if(NOT TARGET sift::io)
  message(FATAL_ERROR "SIFT_BUILD_FUZZERS needs sift::io (SIFT_BUILD_CLI=ON)")
endif()
foreach(name csv audio npy)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE sift::io)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
