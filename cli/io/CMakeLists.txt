# sift::io — signal readers (WAV/FLAC/... through libsndfile, CSV, NPY), table writers (CSV,
# NPY + JSON side file, JSON, WAV), atomic output files, progress bars. Depends on none of
# Sift's libraries; libsndfile is private to it.
file(GLOB SIFT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_io STATIC ${SIFT_IO_SOURCES})
add_library(sift::io ALIAS sift_io)
set_target_properties(sift_io PROPERTIES EXPORT_NAME io)
target_include_directories(sift_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sift_io PUBLIC cxx_std_20)
target_include_directories(sift_io PUBLIC $<BUILD_INTERFACE:${SIFT_GENERATED_INCLUDE_DIR}>)  # sift/version.hpp
target_link_libraries(sift_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                              PRIVATE fmt::fmt PkgConfig::SNDFILE)
sift_target_warnings(sift_io)

# An optional component of the installed package: find_package(sift COMPONENTS io).
if(SIFT_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS sift_io EXPORT siftIoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT siftIoTargets NAMESPACE sift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
endif()
