# sift::sim — torsional powertrain model on Eigen and CVODE. SUNDIALS is PRIVATE and confined
# to src/cvode_solver.cpp; sim depends on neither fft nor hht.
file(GLOB SIFT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_sim ${SIFT_SIM_SOURCES})
add_library(sift::sim ALIAS sift_sim)
set_target_properties(sift_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(sift_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sift_sim PUBLIC cxx_std_20)
target_link_libraries(sift_sim PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
sift_target_warnings(sift_sim)
