# benchmarks
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# bench_map_build: SurfelMap::build() against a plain-PCL, vox_nav-style reference pipeline (paper Sec. III-A).
add_executable(bench_map_build bench_map_build.cpp terrain.hpp)
target_include_directories(bench_map_build PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_map_build PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_map_build PRIVATE
  surfel_nav::surfel_nav ${PCL_LIBRARIES} nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(bench_map_build PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)

if(SURFEL_NAV_BUILD_TESTS)
  # Small enough to finish in well under a second, reference included.
  add_test(NAME bench_map_build_smoke
           COMMAND bench_map_build --points 20000 --json ${CMAKE_CURRENT_BINARY_DIR}/bench_map_build_smoke.json)
  set_tests_properties(bench_map_build_smoke PROPERTIES TIMEOUT 60 LABELS benchmark)
endif()
