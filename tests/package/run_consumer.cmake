# ctest PackageConsumer and PackageSubdirectory: build a project outside Sift that uses the three
# libraries, and run it.
#   MODE=find_package (default): install the build tree into a scratch prefix, then configure
#     and build consumer/ against it with find_package(sift);
#   MODE=subdirectory: configure and build subdirectory/, which add_subdirectory()s the Sift
#     source tree ROOT (the libraries are compiled again, in the scratch folder).
#   cmake -DBUILD=<sift build dir> -DSOURCE=<this folder> -DWORK=<scratch dir> [-DMODE=...]
#         [-DROOT=<sift source dir>] [-DJOBS=N] -P run_consumer.cmake
if(NOT MODE)
  set(MODE find_package)
endif()
if(NOT JOBS)
  set(JOBS 2)
endif()
file(REMOVE_RECURSE ${WORK})
if(MODE STREQUAL "find_package")
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install into ${WORK}/prefix failed (${rc})")
  endif()
  # The installed program finds what it loads on first use (libsndfile, and the picture module
  # under <libdir>/sift) from where it was installed, not from the build or the source tree.
  set(sift ${WORK}/prefix/bin/sift)
  execute_process(COMMAND ${sift} simulate sweep --duration 0.2 --fs 2000 --channels accel_J2
                          -o ${WORK}/trace.wav --quiet RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0)
    execute_process(COMMAND ${sift} stft ${WORK}/trace.wav --png ${WORK}/trace.png --quiet
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
  endif()
  if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/trace.png)
    message(FATAL_ERROR "the installed sift could not write audio and draw it (${rc}): ${err}")
  endif()
  set(project_dir ${SOURCE}/consumer)
  set(configure_args -DCMAKE_PREFIX_PATH=${WORK}/prefix)
elseif(MODE STREQUAL "subdirectory")
  set(project_dir ${SOURCE}/subdirectory)
  set(configure_args -DSIFT_SOURCE_DIR=${ROOT})
else()
  message(FATAL_ERROR "run_consumer: MODE=${MODE} is neither find_package nor subdirectory")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${project_dir} -B ${WORK}/build -G Ninja
                        -DCMAKE_BUILD_TYPE=Release ${configure_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build -j ${JOBS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed: ${out}")
endif()
file(REMOVE_RECURSE ${WORK})
