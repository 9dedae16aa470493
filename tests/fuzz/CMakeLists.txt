# libFuzzer targets for the readers, the powertrain configuration and the option parser (clang
# only: configure with the `fuzz` preset, which instruments everything it builds; `make fuzz`
# builds only these targets and what they link: sift::io for the readers, sift::sim for
# fuzz_config, every library for the parser's command tree).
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

# The powertrain configuration reader: its one source file from cli/pipeline (the rest of the
# pipeline, with cairo and the analysis libraries, is not needed) on sift::io and sift::sim.
add_executable(fuzz_config fuzz_config.cpp ${PROJECT_SOURCE_DIR}/cli/pipeline/powertrain_config.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(fuzz_config PRIVATE sift::io sift::sim fmt::fmt nlohmann_json::nlohmann_json)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)

# The option parser: the program's whole command tree (the commands' objects), parsed with the
# commands' actions skipped.
add_executable(fuzz_args fuzz_args.cpp)
target_link_libraries(fuzz_args PRIVATE sift_commands sift_app)
target_link_options(fuzz_args PRIVATE -fsanitize=fuzzer)
