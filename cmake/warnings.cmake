# sift_target_warnings(<target>): Sift's warning flags, PRIVATE to the target (never exported).
# A function rather than an INTERFACE library: linking an interface target, even wrapped in
# $<BUILD_INTERFACE:...>, makes the build-tree export() of the static libraries fail.
set(SIFT_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion -Wundef
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
  -Wimplicit-fallthrough)
# GCC 12 at -O2/-O3 reports -Wrestrict inside libstdc++'s own std::string operator+ (GCC bug
# 105329, a false positive fixed in GCC 13); it would fail -Werror builds on correct code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND SIFT_WARNING_FLAGS -Wno-restrict)
endif()
if(SIFT_WERROR)
  list(APPEND SIFT_WARNING_FLAGS -Werror)
endif()
function(sift_target_warnings target)
  target_compile_options(${target} PRIVATE ${SIFT_WARNING_FLAGS})
endfunction()
