# sift::fft — FFTW-backed transforms. FFTW is PRIVATE: no public header may include fftw3.h.
file(GLOB SIFT_FFT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_fft ${SIFT_FFT_SOURCES})
add_library(sift::fft ALIAS sift_fft)
set_target_properties(sift_fft PROPERTIES EXPORT_NAME fft)
target_include_directories(sift_fft PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sift_fft PUBLIC cxx_std_20)
target_link_libraries(sift_fft PUBLIC Eigen3::Eigen PRIVATE FFTW3::fftw3)
sift_target_warnings(sift_fft)
