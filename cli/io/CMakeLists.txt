# sift::io — signal readers (WAV/FLAC/... through libsndfile, CSV, NPY), table writers (CSV,
# NPY + JSON side file, JSON, WAV), atomic output files, progress bars. Depends on none of
# Sift's libraries; libsndfile is private to it, loaded when audio is first read or written.
file(GLOB SIFT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sift_io STATIC ${SIFT_IO_SOURCES})
add_library(sift::io ALIAS sift_io)
set_target_properties(sift_io PROPERTIES EXPORT_NAME io)
target_include_directories(sift_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sift_io PUBLIC cxx_std_20)
target_include_directories(sift_io PUBLIC $<BUILD_INTERFACE:${SIFT_GENERATED_INCLUDE_DIR}>)  # sift/version.hpp
# libsndfile is loaded on first use (src/sndfile_api.cpp), not linked: only its header is
# needed here, and its soname, read from the library found at configure time.
target_include_directories(sift_io PRIVATE ${SNDFILE_INCLUDE_DIRS})
set(SIFT_SNDFILE_SONAME libsndfile.so.1)
if(CMAKE_OBJDUMP AND SNDFILE_LINK_LIBRARIES)
  list(GET SNDFILE_LINK_LIBRARIES 0 sndfile_library)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${sndfile_library} OUTPUT_VARIABLE sndfile_headers
                  ERROR_QUIET)
  if(sndfile_headers MATCHES "SONAME +([^ \n]+)")
    set(SIFT_SNDFILE_SONAME ${CMAKE_MATCH_1})
  endif()
endif()
message(STATUS "libsndfile is loaded at run time as ${SIFT_SNDFILE_SONAME}")
set_source_files_properties(src/sndfile_api.cpp PROPERTIES
  COMPILE_DEFINITIONS SIFT_SNDFILE_SONAME="${SIFT_SNDFILE_SONAME}")
target_link_libraries(sift_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                              PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
sift_target_warnings(sift_io)

# An optional component of the installed package: find_package(sift COMPONENTS io).
if(SIFT_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS sift_io EXPORT siftIoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT siftIoTargets NAMESPACE sift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sift)
endif()
