# Google Benchmark programs, one per module: tests/bench/bench_<module>.cpp -> bench_<module>.
# Each also gets a ctest smoke run (label 'bench', tiny time budget) so that it cannot rot.
find_package(benchmark 1.7 REQUIRED)
foreach(module fft hht sim)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/bench_${module}.cpp)
  if(EXISTS ${src})
    add_executable(bench_${module} ${src})
    target_link_libraries(bench_${module} PRIVATE sift::${module} benchmark::benchmark_main)
    sift_target_warnings(bench_${module})
    add_test(NAME BenchSmoke.${module} COMMAND bench_${module} --benchmark_min_time=0.001
                                               "--benchmark_filter=.*/(1024|4096)$|^[^/]*$")
    set_tests_properties(BenchSmoke.${module} PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endforeach()
