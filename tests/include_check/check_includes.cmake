# Fails when an #include runs against the module graph
#   libraries:  hht -> fft;  sim alone
#   program:    io <- plot <- pipeline (+ fft, hht, sim) <- study <- app
#   fft/ includes nothing of hht/, sim/, cli/;  hht/ nothing of sim/, cli/;  sim/ nothing of fft/, hht/, cli/;
#   cli/io/ nothing of Sift's libraries, plot, pipeline, study, app; cli/plot/ nothing above io;
#   cli/pipeline/ nothing of study/, app/; cli/study/ nothing of app/;
#   python/ (the bindings) sits beside study, on pipeline: nothing of study/, app/, CLI11;
#   no public header (*/include/**) includes fftw3.h, a SUNDIALS header, sndfile.h or cairo;
#   fftw3.h appears in one source file of fft/ only; SUNDIALS headers appear only in sim/src/cvode/,
#   and CVODE's own (cvode/cvode*.h) in one source file there (the integrator);
#   sndfile.h in one file of cli/io/src (the loader), cairo in one of cli/plot/src/cairo (the
#   picture module), CLI11 in two files of cli/app only.
# Usage: cmake -DROOT=<tree> -P check_includes.cmake
if(NOT ROOT)
  message(FATAL_ERROR "check_includes: pass -DROOT=<source tree>")
endif()
set(violations "")
set(sundials_re "(sundials|cvode|cvodes|nvector|sunmatrix|sunlinsol|sunnonlinsol)/")

function(scan module forbidden_re)
  file(GLOB_RECURSE files ${ROOT}/${module}/*.hpp ${ROOT}/${module}/*.cpp ${ROOT}/${module}/*.h)
  foreach(f ${files})
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      if(line MATCHES "${forbidden_re}")
        list(APPEND violations "${f}: '${line}' crosses the module graph")
      endif()
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

set(program_re "sift/(cli|io|plot)/|cli/|pipeline/|study/|app/|CLI/|cairo|sndfile")
scan(fft "[<\"](sift/(hht|sim)/|hht/|sim/|${program_re}|${sundials_re})")
scan(hht "[<\"](sift/sim/|sim/|${program_re}|${sundials_re}|fftw3)")
scan(sim "[<\"](sift/(fft|hht)/|fft/|hht/|${program_re}|fftw3)")
set(above_io_re "sift/(fft|hht|sim|plot)/|pipeline/|study/|app/|CLI/")
scan(cli/io "[<\"](${above_io_re}|cairo|fftw3|${sundials_re})")
scan(cli/plot "[<\"](sift/(fft|hht|sim)/|pipeline/|study/|app/|CLI/|sndfile|fftw3|${sundials_re})")
scan(cli/pipeline "[<\"](study/|app/|CLI/|cairo|sndfile|fftw3|${sundials_re})")
scan(cli/study "[<\"](app/|CLI/|cairo|sndfile|fftw3|${sundials_re})")
scan(python "[<\"](study/|app/|CLI/|cairo|sndfile|fftw3|${sundials_re})")

file(GLOB_RECURSE public_headers ${ROOT}/*/include/*.hpp ${ROOT}/*/include/*.h
     ${ROOT}/cli/*/include/*.hpp)
foreach(f ${public_headers})
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(line MATCHES "[<\"](fftw3\\.h|sndfile\\.h|sndfile\\.hh|cairo|${sundials_re})")
      list(APPEND violations "${f}: public header includes a private dependency: '${line}'")
    endif()
  endforeach()
endforeach()

function(count_includers module re max what)
  file(GLOB_RECURSE files ${ROOT}/${module}/*.hpp ${ROOT}/${module}/*.cpp)
  set(users "")
  foreach(f ${files})
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]${re}")
    if(lines)
      list(APPEND users ${f})
    endif()
  endforeach()
  list(LENGTH users n)
  if(n GREATER max)
    list(APPEND violations "${what} is included by ${n} files (at most ${max}): ${users}")
  endif()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()
count_includers(fft "fftw3\\.h" 1 "fftw3.h")

# SUNDIALS stays in sim/src/cvode/ (the integrator and the workarounds that fill SUNDIALS' ops
# tables), and only one file includes CVODE itself. A quoted include that names a file next to
# the includer ("cvode/integrator.hpp" from sim/src/) is Sift's own, not SUNDIALS'.
file(GLOB_RECURSE sim_files ${ROOT}/sim/*.hpp ${ROOT}/sim/*.cpp ${ROOT}/sim/*.h)
set(cvode_users "")
foreach(f ${sim_files})
  get_filename_component(dir ${f} DIRECTORY)
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(NOT line MATCHES "[<\"](${sundials_re}[^>\"]*)[>\"]")
      continue()
    endif()
    set(header ${CMAKE_MATCH_1})
    if(line MATCHES "\"" AND EXISTS ${dir}/${header})
      continue()
    endif()
    if(NOT f MATCHES "/sim/src/cvode/[^/]+$")
      list(APPEND violations "${f}: SUNDIALS header outside sim/src/cvode/: '${line}'")
    endif()
    if(header MATCHES "^cvode/")
      list(APPEND cvode_users ${f})
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES cvode_users)
list(LENGTH cvode_users n)
if(n GREATER 1)
  list(APPEND violations "CVODE's headers are included by ${n} files (at most 1): ${cvode_users}")
endif()
count_includers(cli "CLI/" 2 "CLI11")
count_includers(cli "sndfile\\.h" 1 "libsndfile (loaded by cli/io/src/sndfile_api)")
count_includers(cli "cairo" 1 "cairo (the picture module, cli/plot/src/cairo/)")

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "include-direction check failed:\n  ${text}")
endif()
message(STATUS "include-direction check: clean")
