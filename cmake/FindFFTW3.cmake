# Finds FFTW 3 (double precision) through pkg-config and defines FFTW3::fftw3.
# FFTW's own CMake package is broken on Debian (FFTW/fftw3#130), so it is never used.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_FFTW3 QUIET IMPORTED_TARGET fftw3)
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(FFTW3 REQUIRED_VARS PC_FFTW3_LIBRARIES VERSION_VAR PC_FFTW3_VERSION)
if(FFTW3_FOUND AND NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 INTERFACE IMPORTED)
  target_link_libraries(FFTW3::fftw3 INTERFACE PkgConfig::PC_FFTW3)
endif()
