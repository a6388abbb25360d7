# benchmarks
find_package(nlohmann_json REQUIRED)
# The PCL reference pipeline of bench_map_build.
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters sample_consensus segmentation kdtree)
find_package(CLI11 REQUIRED)

# bench_map_build: SurfelMap::build() against a plain-PCL, vox_nav-style reference pipeline (paper Sec. III-A).
add_executable(bench_map_build bench_map_build.cpp terrain.hpp)
target_include_directories(bench_map_build PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_map_build PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_map_build PRIVATE
  surfel_nav::surfel_nav bench_common ${PCL_LIBRARIES} nlohmann_json::nlohmann_json CLI11::CLI11)
surfel_nav_warnings(bench_map_build)

if(SURFEL_NAV_BUILD_TESTS AND BUILD_TESTING)
  # Small enough to finish in well under a second, reference included.
  add_test(NAME bench_map_build_smoke
           COMMAND bench_map_build --points 20000 --json ${CMAKE_CURRENT_BINARY_DIR}/bench_map_build_smoke.json)
  set_tests_properties(bench_map_build_smoke PROPERTIES TIMEOUT 60 LABELS benchmark)
endif()

# ------------------------------------------------------------------------------------------------------------
# Planning benchmarks (paper Sec. IV): shared code, then one executable per experiment.
add_library(bench_common STATIC bench_common.cpp bench_common.hpp ompl_log.cpp ompl_log.hpp)
target_include_directories(bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_common PUBLIC surfel_nav::surfel_nav nlohmann_json::nlohmann_json CLI11::CLI11)
surfel_nav_warnings(bench_common)

function(surfel_nav_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bench_common)
  surfel_nav_warnings(${name})
endfunction()

surfel_nav_bench(bench_planners bench_planners.cpp)
surfel_nav_bench(bench_objectives bench_objectives.cpp)
surfel_nav_bench(bench_baselines bench_baselines.cpp)

find_package(benchmark REQUIRED)
surfel_nav_bench(bench_micro bench_micro.cpp micro_reference.cpp micro_reference.hpp terrain.hpp)
target_include_directories(bench_micro PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_micro PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_micro PRIVATE benchmark::benchmark ${PCL_LIBRARIES})
# The published approach's validity check (FCL against an OctoMap): benchmark-only dependencies (Debian
# libfcl-dev, liboctomap-dev; scripts/install-deps installs them). Without them bench_micro leaves it out.
find_package(fcl QUIET)
find_package(octomap QUIET)
if(fcl_FOUND AND octomap_FOUND)
  target_include_directories(bench_micro PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_micro PRIVATE fcl ${OCTOMAP_LIBRARIES})
  target_compile_definitions(bench_micro PRIVATE SURFEL_NAV_HAVE_FCL_OCTOMAP=1)
else()
  target_compile_definitions(bench_micro PRIVATE SURFEL_NAV_HAVE_FCL_OCTOMAP=0)
  message(STATUS "bench_micro: FCL or OctoMap not found, its reference_fcl_octomap benchmark is left out")
endif()

if(SURFEL_NAV_BUILD_TESTS)
  # Each planning benchmark on a tiny problem: a small scene, 2 problems, 0.2 s per plan, a short verification.
  set(_smoke ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  add_test(NAME bench_planners_smoke
           COMMAND bench_planners --scene flat --problems 2 --min-distance 10 --max-distance 25 --verify-time 2
                   --time 0.2 --planners RRTConnect,PRMstar --models se2,dubins --out ${_smoke}/planners)
  # One per class of the hard set (scripts/bench-hard): the generator must find problems of each class, and
  # unreachable queries where the map has them (bench_planners exits 1 on an empty set).
  add_test(NAME bench_planners_multilevel_smoke
           COMMAND bench_planners --scene car_park --class multilevel --problems 2 --min-distance 10 --max-distance 80
                   --verify-planner RRTConnect --verify-time 5 --time 0.2 --planners RRTstar,RRTConnect --models se2
                   --out ${_smoke}/multilevel)
  add_test(NAME bench_planners_pocket_smoke
           COMMAND bench_planners --scene pockets --class pocket --problems 2 --min-distance 5 --max-distance 60
                   --verify-planner RRTConnect --verify-time 5 --time 0.2 --planners RRTstar,RRTConnect --models se2
                   --out ${_smoke}/pocket)
  add_test(NAME bench_planners_scan_smoke
           COMMAND bench_planners --scene lidar_scan --class scan --problems 2 --min-distance 5 --max-distance 30
                   --verify-planner RRTConnect --verify-time 5 --time 0.2 --planners RRTstar,RRTConnect --models se2
                   --out ${_smoke}/scan)
  add_test(NAME bench_planners_long_smoke
           COMMAND bench_planners --terrain 260 --class long --problems 2 --min-distance 150 --max-distance 200
                   --verify-planner RRTConnect --verify-time 5 --time 0.2 --planners RRTstar,RRTConnect --models se2
                   --out ${_smoke}/long)
  add_test(NAME bench_objectives_smoke
           COMMAND bench_objectives --scene rough_patch --problems 2 --min-distance 10 --max-distance 25
                   --verify-time 2 --time 0.2 --out ${_smoke}/objectives)
  add_test(NAME bench_baselines_smoke
           COMMAND bench_baselines --scene bridge --problems 2 --min-distance 10 --max-distance 25 --verify-time 2
                   --time 0.2 --out ${_smoke}/baselines)
  add_test(NAME bench_micro_smoke
           COMMAND bench_micro --points 20000 --repetitions 1 --min-time 0.01 --json ${_smoke}/micro.json)
  set_tests_properties(bench_planners_smoke bench_planners_multilevel_smoke bench_planners_pocket_smoke
                       bench_planners_scan_smoke bench_planners_long_smoke bench_objectives_smoke
                       bench_baselines_smoke bench_micro_smoke PROPERTIES TIMEOUT 120 LABELS benchmark)
endif()
