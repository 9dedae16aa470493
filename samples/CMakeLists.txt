# Sample programs: one topic each, printing a checkable result. samples/<name>.cpp -> sample_<name>,
# and a ctest Sample.<name> (label `samples`) that compares its output with samples/<name>.out
# number by number (tolerance 1e-6 relative, 1e-9 absolute; other words exactly) through
# tests/support/answer_compare.cpp. A sample without its answer file fails that test.
file(GLOB sample_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${sample_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(sample_${name} ${src})
  target_link_libraries(sample_${name} PRIVATE sift::fft sift::hht sift::sim)
  sift_target_warnings(sample_${name})
  if(SIFT_BUILD_TESTS)
    add_test(NAME Sample.${name}
             COMMAND sift_answer_compare ${CMAKE_CURRENT_SOURCE_DIR}/${name}.out
                     $<TARGET_FILE:sample_${name}>)
    set_tests_properties(Sample.${name} PROPERTIES LABELS samples)
  endif()
endforeach()
