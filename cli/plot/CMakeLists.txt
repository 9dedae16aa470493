# sift::plot — figures (heat maps, line panels, markers), colour maps, ticks, and their
# rendering to PNG and SVG. cairo and fontconfig are private to it; files go through sift::io.
file(GLOB SIFT_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_plot STATIC ${SIFT_PLOT_SOURCES})
add_library(sift::plot ALIAS sift_plot)
set_target_properties(sift_plot PROPERTIES EXPORT_NAME plot)
target_include_directories(sift_plot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sift_plot PUBLIC cxx_std_20)
target_link_libraries(sift_plot PUBLIC sift::io Eigen3::Eigen
                                PRIVATE fmt::fmt PkgConfig::CAIRO PkgConfig::FONTCONFIG)
sift_target_warnings(sift_plot)

# An optional component of the installed package: find_package(sift COMPONENTS plot).
if(SIFT_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS sift_plot EXPORT siftPlotTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT siftPlotTargets NAMESPACE sift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
endif()
