# libFuzzer targets (Clang only; SURFEL_NAV_BUILD_FUZZERS=ON). Each is built with
# -fsanitize=fuzzer,address,undefined against the library built with the same sanitizers, and gets a short
# bounded run in ctest: a fixed seed, a fixed number of inputs per target (about 20 s each on this 2-core
# machine) and a fresh scratch corpus on top of the committed one (fuzz/corpus/<target>/). So a ctest run
# executes the same inputs on any machine: a slower one takes longer (up to the time cap), it does not
# explore less, and a faster one does not explore more. A longer run: scripts/fuzz TARGET SECONDS
set(SURFEL_NAV_FUZZ_RUNS_SCALE 1 CACHE STRING "Multiplier of the per-target -runs of the ctest fuzz runs")
set(SURFEL_NAV_FUZZ_SECONDS 240 CACHE STRING "libFuzzer -max_total_time cap of one ctest fuzz run [s]")
add_custom_target(surfel_nav_fuzzers)

function(surfel_nav_fuzzer name runs)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE surfel_nav::surfel_nav)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # public headers only
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(surfel_nav_fuzzers ${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  # The committed corpus is read only; new inputs go to a scratch corpus in the build tree, emptied first
  # (SURFEL_NAV_FUZZ_FRESH) so that what earlier runs found does not change what this one executes. A crash,
  # a leak, a timeout (-timeout s for one input) or too much memory makes libFuzzer exit non-zero: the test
  # fails, and the input is left in ctest-work/<target>/artifacts/.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/ctest-work/${name})
  math(EXPR total_runs "${runs} * ${SURFEL_NAV_FUZZ_RUNS_SCALE}")
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 SURFEL_NAV_FUZZ_FRESH=1
      ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${corpus} ${work}
      -runs=${total_runs} -max_total_time=${SURFEL_NAV_FUZZ_SECONDS} -seed=1 -rss_limit_mb=1024
      -timeout=10 -max_len=65536)
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 600 LABELS fuzz)
endfunction()

surfel_nav_fuzzer(fuzz_map_build 2000 fuzz_map_build.cpp)
surfel_nav_fuzzer(fuzz_pcd 20000 fuzz_cloud_file.cpp)
surfel_nav_fuzzer(fuzz_ply 20000 fuzz_cloud_file.cpp)
target_compile_definitions(fuzz_ply PRIVATE SURFEL_NAV_FUZZ_PLY)
surfel_nav_fuzzer(fuzz_map_load 12000 fuzz_map_load.cpp)
target_include_directories(fuzz_map_load PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io/checksum.hpp: the forged checksum

# The tools' YAML configuration loader lives in examples/common (surfel_nav_tools_common): fuzzed when the
# examples are part of this build.
if(TARGET surfel_nav_tools_common)
  surfel_nav_fuzzer(fuzz_config 10000 fuzz_config.cpp)
  target_link_libraries(fuzz_config PRIVATE surfel_nav_tools_common)
else()
  message(STATUS "surfel_nav: fuzz_config needs the examples (SURFEL_NAV_BUILD_EXAMPLES=ON); not built")
endif()
