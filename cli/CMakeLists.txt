# The program side of Sift, as layers with one-way dependencies (checked by
# tests/include_check):
#   io/        sift::io     readers, writers, atomic files (exported, installable)
#   plot/      sift::plot   figures rendered with cairo (exported, installable)
#   pipeline/  sift_pipeline  what commands and study share: input selection, the decomposition
#                           and Hilbert-spectrum settings, ridges, figures of spectra, the
#                           powertrain configuration file (internal)
#   study/     sift_study   the paper's study, stage by stage (internal)
#   app/       the sift program: the command-line facade over CLI11 (args.*), the option
#              groups, and one file per command in app/commands/ that registers itself; the
#              commands are compiled into the executable so that no registrar is dropped.
add_subdirectory(io)
add_subdirectory(plot)

file(GLOB SIFT_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
add_library(sift_pipeline STATIC ${SIFT_PIPELINE_SOURCES})
target_include_directories(sift_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sift_pipeline PUBLIC sift::io sift::plot sift::fft sift::hht sift::sim
                                           nlohmann_json::nlohmann_json fmt::fmt)
sift_target_warnings(sift_pipeline)

file(GLOB SIFT_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
add_library(sift_study STATIC ${SIFT_STUDY_SOURCES})
target_link_libraries(sift_study PUBLIC sift_pipeline)
sift_target_warnings(sift_study)

add_library(sift_app STATIC ${CMAKE_CURRENT_SOURCE_DIR}/app/args.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/command.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/option_groups.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_util.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/interrupt.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/wisdom_cache.cpp)
target_link_libraries(sift_app PUBLIC sift_study PRIVATE CLI11::CLI11)
sift_target_warnings(sift_app)

# The commands register themselves (a static Registrar in each file), so their objects must be
# linked whole: an object library, linked into the program and into the option-parser fuzzer
# (tests/fuzz/fuzz_args.cpp), never a static archive that would drop them.
file(GLOB SIFT_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/commands/*.cpp)
add_library(sift_commands OBJECT ${SIFT_COMMAND_SOURCES})
target_link_libraries(sift_commands PUBLIC sift_app)
sift_target_warnings(sift_commands)

add_executable(sift ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
target_link_libraries(sift PRIVATE sift_commands sift_app CLI11::CLI11)
sift_target_warnings(sift)
set_target_properties(sift PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(SIFT_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS sift RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The paper's powertrain as a configuration file to copy and edit (sift simulate --config);
  # the program's default is the same Table 1-3 parameters, built in.
  install(FILES ${PROJECT_SOURCE_DIR}/samples/dct_powertrain.json
          DESTINATION ${CMAKE_INSTALL_DATADIR}/sift/examples)
endif()
