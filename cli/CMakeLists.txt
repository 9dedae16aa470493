# The sift program. Everything testable lives in sift_cli_core (signal I/O, plotting, shared
# option helpers); each command is one file in src/commands/ that registers itself, compiled
# straight into the executable so that its registrar object is never dropped by the linker.
file(GLOB SIFT_CLI_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/plot/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/study/*.cpp)
add_library(sift_cli_core STATIC ${SIFT_CLI_CORE_SOURCES})
target_include_directories(sift_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sift_cli_core PUBLIC cxx_std_20)
target_compile_definitions(sift_cli_core PUBLIC SIFT_VERSION="${PROJECT_VERSION}"
                           SIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sift_cli_core
  PUBLIC sift::fft sift::hht sift::sim CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
         PkgConfig::CAIRO
  PRIVATE PkgConfig::SNDFILE PkgConfig::FONTCONFIG)
sift_target_warnings(sift_cli_core)

file(GLOB SIFT_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/commands/*.cpp)
add_executable(sift ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp ${SIFT_COMMAND_SOURCES})
target_link_libraries(sift PRIVATE sift_cli_core)
sift_target_warnings(sift)
set_target_properties(sift PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
