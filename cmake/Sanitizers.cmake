# Sanitizer and fuzzer instrumentation of the library (and, through its build-tree usage requirements, of
# everything in this build that links it: tests and fuzzers). Nothing of it reaches the installed package.
#
#   SURFEL_NAV_SANITIZE="address,undefined"  ASan + UBSan (GCC or Clang); every UBSan report is fatal
#   SURFEL_NAV_SANITIZE="thread"             TSan. Use Clang: its OpenMP runtime (libomp) tells TSan about
#                                            its barriers through the Archer tool (OMP_TOOL_LIBRARIES), which
#                                            GCC's libgomp cannot; scripts/test does this.
#   SURFEL_NAV_BUILD_FUZZERS=ON              Clang only: adds -fsanitize=fuzzer-no-link (coverage; no
#                                            comparison tracing in the numeric sources, see
#                                            surfel_nav_fuzz_numeric_sources) and, unless SURFEL_NAV_SANITIZE
#                                            says otherwise, address,undefined.
set(SURFEL_NAV_SANITIZE "" CACHE STRING "Sanitizers for the library and tests: \"address,undefined\", \"thread\" or empty")
# Appended after the sanitizer flags, e.g. -fno-sanitize=float-cast-overflow to fuzz past a known open bug.
set(SURFEL_NAV_SANITIZE_EXTRA_FLAGS "" CACHE STRING "Extra flags after the sanitizer flags (a ;-list)")

set(SURFEL_NAV_SANITIZER_FLAGS "")
if(SURFEL_NAV_BUILD_FUZZERS AND NOT SURFEL_NAV_SANITIZE)
  set(SURFEL_NAV_SANITIZE "address,undefined")
endif()

if(SURFEL_NAV_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "SURFEL_NAV_SANITIZE needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  string(REPLACE "," ";" _surfel_nav_sans "${SURFEL_NAV_SANITIZE}")
  foreach(_s IN LISTS _surfel_nav_sans)
    if(NOT _s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "SURFEL_NAV_SANITIZE: unknown sanitizer '${_s}' (address, undefined, thread, leak)")
    endif()
  endforeach()
  if("thread" IN_LIST _surfel_nav_sans AND "address" IN_LIST _surfel_nav_sans)
    message(FATAL_ERROR "SURFEL_NAV_SANITIZE: thread and address cannot be combined")
  endif()
  set(_surfel_nav_list "${SURFEL_NAV_SANITIZE}")
  # GCC's -fsanitize=undefined leaves out float-cast-overflow (Clang's includes it): a NaN, an Inf or a huge
  # coordinate cast to int is exactly the bug a point-cloud library must not have.
  if("undefined" IN_LIST _surfel_nav_sans AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    string(APPEND _surfel_nav_list ",float-cast-overflow")
  endif()
  list(APPEND SURFEL_NAV_SANITIZER_FLAGS -fsanitize=${_surfel_nav_list} -fno-omit-frame-pointer
       -fno-sanitize-recover=all ${SURFEL_NAV_SANITIZE_EXTRA_FLAGS})
  message(STATUS "surfel_nav: sanitizers ${_surfel_nav_list}")
endif()

set(SURFEL_NAV_FUZZER_COMPILE_FLAGS "")
if(SURFEL_NAV_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SURFEL_NAV_BUILD_FUZZERS needs Clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(SURFEL_NAV_FUZZER_COMPILE_FLAGS -fsanitize=fuzzer-no-link)
endif()

# Debian's GCC links with --as-needed, its Clang does not: without it a Clang-built library would load every
# PCL library (and through libpcl_io the OpenNI2 driver, whose load-time constructor unlocks a mutex it never
# locked, a TSan report before main) although surfel_nav uses none of their code. Same dependencies as GCC.
set(SURFEL_NAV_SANITIZER_LINK_FLAGS ${SURFEL_NAV_SANITIZER_FLAGS})
if(SURFEL_NAV_SANITIZER_FLAGS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  list(APPEND SURFEL_NAV_SANITIZER_LINK_FLAGS -Wl,--as-needed)
endif()

# Instruments `target` and, in this build tree only, everything that links it.
function(surfel_nav_instrument target)
  if(SURFEL_NAV_SANITIZER_FLAGS OR SURFEL_NAV_FUZZER_COMPILE_FLAGS)
    target_compile_options(${target} PUBLIC
      "$<BUILD_INTERFACE:${SURFEL_NAV_SANITIZER_FLAGS};${SURFEL_NAV_FUZZER_COMPILE_FLAGS}>")
    target_link_options(${target} PUBLIC "$<BUILD_INTERFACE:${SURFEL_NAV_SANITIZER_LINK_FLAGS}>")
  endif()
endfunction()

# The map build's numeric stages (k-d tree, RANSAC, least squares, critics, column passes) keep their coverage
# counters but lose libFuzzer's comparison tracing: it tells the fuzzer nothing in a loop over points, and it
# ran those loops 50-100x slower than a release build, so inputs of a few thousand points took over
# libFuzzer's 10 s per input. The parsers and validators keep it (it finds their magic values).
function(surfel_nav_fuzz_numeric_sources)
  if(SURFEL_NAV_BUILD_FUZZERS)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
  endif()
endfunction()
