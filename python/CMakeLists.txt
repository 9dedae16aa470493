# The Python package `sift`: the extension module sift._sift (pybind11) and the pure-Python
# package around it, laid out in <build>/python/sift so that PYTHONPATH=<build>/python imports
# it, and installed into the interpreter's site-packages. Set Python3_EXECUTABLE to choose the
# interpreter (the presets leave it to FindPython3; Debian's is /usr/bin/python3).
if(NOT SIFT_BUILD_CLI)
  if(SIFT_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "SIFT_BUILD_PYTHON=ON requires SIFT_BUILD_CLI (the bindings use sift::io "
                        "and the CLI's pipeline)")
  endif()
  return()
endif()

# Debian's interpreter, the one its python3-numpy/-scipy/-distributed packages serve, unless the
# caller names another (a python3 earlier on PATH, pyenv's say, would lack them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(_sift_python_required)
if(SIFT_BUILD_PYTHON STREQUAL "ON")
  set(_sift_python_required REQUIRED)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module ${_sift_python_required})
if(Python3_FOUND)
  find_package(pybind11 CONFIG ${_sift_python_required})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python package: off (needs pybind11-dev and python3-dev; SIFT_BUILD_PYTHON=AUTO)")
  return()
endif()
message(STATUS "Python package: on, for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(SIFT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
file(GLOB SIFT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects, and GCC's
# lto-wrapper warns "using serial compilation", which -Werror builds would turn into an error).
pybind11_add_module(sift_python MODULE NO_EXTRAS ${SIFT_PYTHON_SOURCES})
target_link_libraries(sift_python PRIVATE sift_pipeline)
target_include_directories(sift_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
sift_target_warnings(sift_python)
# pybind11's numpy.h (dtype::kind() on a descriptor it has just checked) trips GCC 12's
# -Wnull-dereference once inlined into our code; the warning is about the header, not Sift.
target_compile_options(sift_python PRIVATE -Wno-null-dereference)
set_target_properties(sift_python PROPERTIES OUTPUT_NAME _sift
                                             LIBRARY_OUTPUT_DIRECTORY ${SIFT_PYTHON_DIR}/sift)

# The pure-Python files, copied beside the module (configure_file re-copies on change).
file(GLOB SIFT_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/sift
     ${CMAKE_CURRENT_SOURCE_DIR}/sift/*.py ${CMAKE_CURRENT_SOURCE_DIR}/sift/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/sift/py.typed)
foreach(f ${SIFT_PYTHON_FILES})
  configure_file(sift/${f} ${SIFT_PYTHON_DIR}/sift/${f} COPYONLY)
endforeach()

if(SIFT_INSTALL)
  # The interpreter's site-packages relative to its installation base (sysconfig 'data': /usr/local
  # for Debian's python3, whose site-packages is then lib/python3.11/dist-packages): with the
  # default prefix /usr/local, cmake --install puts the package where that interpreter imports
  # it from; with --prefix P, under P the same way (the package consumer test's scratch prefix).
  # Platform-specific and pure files go to the same folder, as on every Debian interpreter.
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
    OUTPUT_VARIABLE _sift_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SIFT_PYTHON_INSTALL_DIR ${_sift_site} CACHE STRING
      "Where cmake --install puts the package sift (relative to the prefix, or absolute)")
  install(TARGETS sift_python LIBRARY DESTINATION ${SIFT_PYTHON_INSTALL_DIR}/sift)
  list(TRANSFORM SIFT_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/sift/)
  install(FILES ${SIFT_PYTHON_FILES} DESTINATION ${SIFT_PYTHON_INSTALL_DIR}/sift)
endif()

if(SIFT_BUILD_TESTS)
  # pytest from the build tree; the CLI comparisons find the program through SIFT_CLI.
  file(GLOB SIFT_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${SIFT_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${SIFT_PYTHON_DIR};SIFT_CLI=$<TARGET_FILE:sift>;OMP_NUM_THREADS=1")
  endforeach()
endif()
