# sift::sim — torsional powertrain model on Eigen and SUNDIALS (CVODE, ARKODE's ERKStep).
# SUNDIALS is PRIVATE and confined to src/cvode/, whose integrator.cpp is the only file that
# calls CVODE and erk_integrator.cpp the only one that calls ARKODE; sim depends on neither fft
# nor hht.
file(GLOB SIFT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(APPEND SIFT_SIM_SOURCES src/cvode/integrator.cpp src/cvode/erk_integrator.cpp
                             src/cvode/sundials_support.cpp)
# Sift's vector operations, dense LU and dense output for CVODE, because Debian's SUNDIALS is
# built at -O0 (SIFT_CVODE_WORKAROUNDS, top-level CMakeLists.txt; docs/performance.md). Without
# them the integrator uses SUNDIALS' serial vector, SUNLinSol_Dense and CVodeGetDky.
if(SIFT_CVODE_WORKAROUNDS)
  list(APPEND SIFT_SIM_SOURCES src/cvode/vector_ops.cpp src/cvode/dense_lu.cpp
                               src/cvode/dense_output.cpp)
endif()
add_library(sift_sim ${SIFT_SIM_SOURCES})
add_library(sift::sim ALIAS sift_sim)
set_target_properties(sift_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(sift_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sift_sim PUBLIC cxx_std_20)
target_compile_definitions(sift_sim PRIVATE
  SIFT_CVODE_WORKAROUNDS=$<IF:$<BOOL:${SIFT_CVODE_WORKAROUNDS}>,1,0>)
target_link_libraries(sift_sim PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
sift_target_warnings(sift_sim)
