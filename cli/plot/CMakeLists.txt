# sift::plot — figures (heat maps, line panels, markers), colour maps, ticks, and their
# rendering to PNG and SVG; files go through sift::io.
#
# The drawing itself, with cairo and fontconfig, is a module of its own (libsift_plot_cairo.so,
# src/cairo/) that sift::plot loads with dlopen the first time a figure is laid out or drawn
# (src/backend.cpp): a `sift` that draws nothing does not load cairo's 19 libraries. The module
# sits in <libdir>/sift beside bin/ (installed, and in the build tree for bin/ and tests/).
include(GNUInstallDirs)
set(SIFT_PLOT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/sift)
file(RELATIVE_PATH SIFT_PLOT_MODULE_RELDIR /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${SIFT_PLOT_MODULE_DIR})

# What the library and the backend share: the figure model, colour maps, ticks, axis mapping.
add_library(sift_plot_figures OBJECT src/axis.cpp src/colormap.cpp src/figure.cpp src/ticks.cpp)
set_target_properties(sift_plot_figures PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sift_plot_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sift_plot_figures PUBLIC cxx_std_20)
target_link_libraries(sift_plot_figures PUBLIC Eigen3::Eigen fmt::fmt)
sift_target_warnings(sift_plot_figures)

# The cairo backend. Only its entry point is exported.
add_library(sift_plot_cairo MODULE src/cairo/render_cairo.cpp $<TARGET_OBJECTS:sift_plot_figures>)
set_target_properties(sift_plot_cairo PROPERTIES
  PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${SIFT_PLOT_MODULE_DIR})
target_include_directories(sift_plot_cairo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sift_plot_cairo PRIVATE sift_plot_figures fmt::fmt PkgConfig::CAIRO
                                              PkgConfig::FONTCONFIG)
sift_target_warnings(sift_plot_cairo)

add_library(sift_plot STATIC src/render.cpp src/backend.cpp $<TARGET_OBJECTS:sift_plot_figures>)
add_library(sift::plot ALIAS sift_plot)
set_target_properties(sift_plot PROPERTIES EXPORT_NAME plot)
target_include_directories(sift_plot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sift_plot PUBLIC cxx_std_20)
target_compile_definitions(sift_plot PRIVATE
  SIFT_PLOT_MODULE_RELDIR="${SIFT_PLOT_MODULE_RELDIR}"
  SIFT_PLOT_MODULE_INSTALLDIR="${CMAKE_INSTALL_FULL_LIBDIR}/sift")
target_link_libraries(sift_plot PUBLIC sift::io Eigen3::Eigen PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
sift_target_warnings(sift_plot)
# Whatever links sift::plot needs the backend built beside it.
add_dependencies(sift_plot sift_plot_cairo)

# An optional component of the installed package: find_package(sift COMPONENTS plot).
if(SIFT_INSTALL)
  install(TARGETS sift_plot EXPORT siftPlotTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS sift_plot_cairo LIBRARY DESTINATION ${SIFT_PLOT_MODULE_DIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT siftPlotTargets NAMESPACE sift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
endif()
