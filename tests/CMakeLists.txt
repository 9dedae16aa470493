# Test suites: one GoogleTest executable per module, built from tests/<module>/*_test.cpp.
include(GoogleTest)

add_library(sift_test_support INTERFACE)
target_include_directories(sift_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(sift_test_support INTERFACE
  SIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIFT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(sift_test_support INTERFACE GTest::gmock GTest::gmock_main Eigen3::Eigen)

# Runs a program and compares its output with an answer file, token by token, numbers within a
# tolerance (the SUNDIALS answer-file idea); used by samples/.
add_executable(sift_answer_compare support/answer_compare.cpp)
target_link_libraries(sift_answer_compare PRIVATE)
sift_target_warnings(sift_answer_compare)

# sift_add_test_suite(<name> <folder> <libs...>): every <folder>/*_test.cpp into one executable,
# every TEST visible to ctest, labelled with the folder name.
function(sift_add_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE sift_test_support ${ARGN})
  sift_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES LABELS ${folder} TIMEOUT 600)
endfunction()

sift_add_test_suite(fft_tests fft sift::fft)
sift_add_test_suite(hht_tests hht sift::hht)
sift_add_test_suite(sim_tests sim sift::sim)
if(SIFT_BUILD_CLI)
  sift_add_test_suite(cli_tests cli sift_app)
  if(TARGET cli_tests)
    add_dependencies(cli_tests sift)
    target_compile_definitions(cli_tests PRIVATE SIFT_EXE="$<TARGET_FILE:sift>")
    target_link_libraries(cli_tests PRIVATE PkgConfig::SNDFILE PkgConfig::CAIRO)
  endif()
endif()

# The module graph runs one way: checked by grepping #include lines (tests/include_check).
add_test(NAME IncludeDirection
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_check/check_includes.cmake)
# ... and the checker itself must catch a wrong-way include planted in a fixture tree.
add_test(NAME IncludeDirectionCatchesViolation
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/include_check/bad_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/include_check/check_includes.cmake)
# One contract-message helper: fft/src/check.hpp, hht/src/check.hpp and sim/src/check.hpp are one
# file but for the namespace (each module keeps its own copy: sim depends on neither); the checker
# must also catch a drifted copy planted in the fixture tree.
add_test(NAME ContractHelpersAgree
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DMODULES=fft,hht,sim -P ${CMAKE_CURRENT_SOURCE_DIR}/include_check/check_helpers_agree.cmake)
add_test(NAME ContractHelpersAgreeCatchesDrift
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/include_check/bad_tree -DMODULES=fft,hht -P ${CMAKE_CURRENT_SOURCE_DIR}/include_check/check_helpers_agree.cmake)
set_tests_properties(ContractHelpersAgreeCatchesDrift PROPERTIES
  PASS_REGULAR_EXPRESSION "hht/src/check\\.hpp differs from fft/src/check\\.hpp")
set_tests_properties(IncludeDirection IncludeDirectionCatchesViolation ContractHelpersAgree
                     ContractHelpersAgreeCatchesDrift PROPERTIES LABELS layout)
set_tests_properties(IncludeDirectionCatchesViolation PROPERTIES
  PASS_REGULAR_EXPRESSION "wrong_way\\.cpp: .* crosses the module graph.*leaky\\.hpp: public header includes")

if(SIFT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The installed package works for a project outside Sift: install into a scratch prefix,
# find_package(sift) from a consumer project, build it and run it (tests/package). Skipped under
# sanitizers, whose instrumented libraries would need the consumer built the same way.
if(SIFT_INSTALL AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME PackageConsumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-consumer
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(PackageConsumer PROPERTIES LABELS package TIMEOUT 600)
endif()
# ... and so does the source tree for a project that add_subdirectory()s it (the libraries are
# compiled again there, on two jobs: about 2 CPU minutes, 63 s on two quiet cores, hence a
# generous timeout for a loaded machine). Skipped under sanitizers too, where it would only
# repeat the release run's check.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME PackageSubdirectory
           COMMAND ${CMAKE_COMMAND} -DMODE=subdirectory -DROOT=${PROJECT_SOURCE_DIR}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-subdirectory -DJOBS=2
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(PackageSubdirectory PROPERTIES LABELS package TIMEOUT 1500)
endif()
