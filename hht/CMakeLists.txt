# sift::hht — EMD and its noise-assisted variants, instantaneous frequency, Hilbert spectra.
file(GLOB SIFT_HHT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_hht ${SIFT_HHT_SOURCES})
add_library(sift::hht ALIAS sift_hht)
set_target_properties(sift_hht PROPERTIES EXPORT_NAME hht)
target_include_directories(sift_hht PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sift_hht PUBLIC cxx_std_20)
target_link_libraries(sift_hht PUBLIC sift::fft Eigen3::Eigen
                               PRIVATE OpenMP::OpenMP_CXX)
sift_target_warnings(sift_hht)
# No contraction of a * b + c into FMA, even where a clone's target (AVX-512) or the user's
# -march has FMA: every kernel path then gives the same bits (docs/performance.md).
target_compile_options(sift_hht PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
# Eigen's own OpenMP parallelism (its matrix products) off: the ensembles parallelise over
# members themselves, and two decompositions running at once in two threads of one process (the
# Python bindings release the GIL) were 5x slower with Eigen's thread pool competing for cores.
target_compile_definitions(sift_hht PRIVATE EIGEN_DONT_PARALLELIZE)
