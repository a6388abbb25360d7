find_package(GTest REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io)  # the adapter's and the readers' tests
include(GoogleTest)

function(surfel_nav_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE surfel_nav::surfel_nav GTest::gtest_main)
  surfel_nav_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# A test that runs the three command-line tools: their paths as SURFEL_NAV_{SCENE,MAP,PLAN}_TOOL, a scratch
# directory `work_dir` (under this build directory) as the macro `work_macro`, nlohmann_json to read their output.
function(surfel_nav_test_uses_tools name work_macro work_dir)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    SURFEL_NAV_SCENE_TOOL="$<TARGET_FILE:surfel_nav_scene>"
    SURFEL_NAV_MAP_TOOL="$<TARGET_FILE:surfel_nav_map>"
    SURFEL_NAV_PLAN_TOOL="$<TARGET_FILE:surfel_nav_plan>"
    ${work_macro}="${CMAKE_CURRENT_BINARY_DIR}/${work_dir}")
  add_dependencies(${name} surfel_nav_scene surfel_nav_map surfel_nav_plan)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${work_dir})
endfunction()

surfel_nav_test(test_cost_critics test_cost_critics.cpp)
# The parameter table and the validators that use it.
surfel_nav_test(test_parameters test_parameters.cpp)
surfel_nav_test(test_surfel_map test_surfel_map.cpp)
# Also white-box: occupantOnSurface's AVX2 lanes against its portable code (a private header).
target_include_directories(test_surfel_map PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_surfel_map PRIVATE OpenMP::OpenMP_CXX)
# White-box: the column grid's walks and its large buffers (private headers), their sources compiled in.
surfel_nav_test(test_column_grid test_column_grid.cpp ${PROJECT_SOURCE_DIR}/src/map/column_grid.cpp
  ${PROJECT_SOURCE_DIR}/src/map/large_buffer.cpp)
target_include_directories(test_column_grid PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_column_grid PRIVATE OpenMP::OpenMP_CXX)
# White-box: the plane fits (a private header), compiled in.
surfel_nav_test(test_plane_fit test_plane_fit.cpp ${PROJECT_SOURCE_DIR}/src/map/plane_fit.cpp)
target_include_directories(test_plane_fit PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_plane_fit PRIVATE OpenMP::OpenMP_CXX)
surfel_nav_test(test_surface_layers test_surface_layers.cpp)
# White-box: the layer rules (a private header), compiled in.
surfel_nav_test(test_layer_rules test_layer_rules.cpp ${PROJECT_SOURCE_DIR}/src/map/surface_layers.cpp
  ${PROJECT_SOURCE_DIR}/src/map/plane_fit.cpp ${PROJECT_SOURCE_DIR}/src/map/column_grid.cpp
  ${PROJECT_SOURCE_DIR}/src/map/large_buffer.cpp)
target_include_directories(test_layer_rules PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_layer_rules PRIVATE OpenMP::OpenMP_CXX)
surfel_nav_test(test_bad_input test_bad_input.cpp)
surfel_nav_test(test_cloud_readers test_cloud_readers.cpp)
# The scenes' geometry, the public voxel filter / z quantisation, and surfel_nav_scene --voxel / --quantize-z.
surfel_nav_test(test_scenes test_scenes.cpp)
if(TARGET surfel_nav_scene)
  target_compile_definitions(test_scenes PRIVATE
    SURFEL_NAV_SCENE_TOOL="$<TARGET_FILE:surfel_nav_scene>"
    SURFEL_NAV_SCENES_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/scenes_work")
  add_dependencies(test_scenes surfel_nav_scene)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/scenes_work)
endif()

# PCL adapter and file reading: the only test that needs PCL headers.
surfel_nav_test(test_pcl_adapter test_pcl_adapter.cpp)
target_include_directories(test_pcl_adapter PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(test_pcl_adapter PRIVATE ${PCL_LIBRARIES})

# Consumer tests (as OMPL's tests/cmake_export): install into a temporary prefix, build a downstream project
# against it with find_package(surfel_nav), run it. consumer_find_package: examples/consumer, a PCL cloud to a
# plan through the umbrella target; consumer_core_only: examples/consumer_core, surfel_nav::core alone.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DMODE=full -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
add_test(NAME consumer_core_only
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer_core
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_core -DMODE=core -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
# Both install into the same build tree's prefix in turn: not at once.
set_tests_properties(consumer_find_package consumer_core_only PROPERTIES TIMEOUT 900 RESOURCE_LOCK install)

surfel_nav_test(test_elevation_state_space test_elevation_state_space.cpp)
surfel_nav_test(test_planning test_planning.cpp)
# The multi-level scenes (car_park, footbridge, gallery, spiral), raw and voxel-downsampled: the route physics allows.
surfel_nav_test(test_multilevel_planning test_multilevel_planning.cpp)
# Regions agree with the motion validator on every scene; unreachable goals, pockets, heading tolerance.
surfel_nav_test(test_regions test_regions.cpp)
# The route guide that follows the tree, and informed sampling from the problem's sampler.
surfel_nav_test(test_route_guide test_route_guide.cpp)
# Approximate solutions begin at the start, for every planner; with the tools built, also path.csv's first row.
surfel_nav_test(test_approximate_paths test_approximate_paths.cpp)
if(TARGET surfel_nav_plan)
  surfel_nav_test_uses_tools(test_approximate_paths SURFEL_NAV_APPROX_WORK_DIR approx_work)
endif()

# ---- Reliability: bad-input matrix, numerical robustness, thread safety, determinism -------------
surfel_nav_test(test_bad_input_matrix test_bad_input_matrix.cpp)
target_include_directories(test_bad_input_matrix PRIVATE ${PCL_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/src)  # io/checksum.hpp
target_link_libraries(test_bad_input_matrix PRIVATE ${PCL_LIBRARIES})
surfel_nav_test(test_numerical_robustness test_numerical_robustness.cpp)
surfel_nav_test(test_thread_safety test_thread_safety.cpp)
# Determinism across processes: test_determinism launches determinism_probe (fresh processes, seeded OMPL).
add_executable(determinism_probe determinism_probe.cpp)
target_link_libraries(determinism_probe PRIVATE surfel_nav::surfel_nav)
surfel_nav_warnings(determinism_probe)
surfel_nav_test(test_determinism test_determinism.cpp)
target_compile_definitions(test_determinism PRIVATE SURFEL_NAV_DETERMINISM_PROBE="$<TARGET_FILE:determinism_probe>")
add_dependencies(test_determinism determinism_probe)
# The committed fuzz seeds stay valid inputs (a seed that no longer parses would make the corpus useless).
surfel_nav_test(test_fuzz_corpus test_fuzz_corpus.cpp)
target_compile_definitions(test_fuzz_corpus PRIVATE SURFEL_NAV_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")

# The command-line tools (examples/), run as a user runs them: outputs, exit statuses, bad input.
if(TARGET surfel_nav_plan)
  surfel_nav_test(test_tools test_tools.cpp)
  surfel_nav_test_uses_tools(test_tools SURFEL_NAV_TOOLS_WORK_DIR tools_work)
endif()
# README.md's parameter tables are the ones generated from the tools' configuration table.
if(TARGET surfel_nav_tools_common)
  surfel_nav_test(test_readme_tables test_readme_tables.cpp)
  target_link_libraries(test_readme_tables PRIVATE surfel_nav_tools_common)
  target_compile_definitions(test_readme_tables PRIVATE SURFEL_NAV_README="${PROJECT_SOURCE_DIR}/README.md")
  # The pictures' PNG files, read back by libpng (an independent decoder; the tools write PNG with zlib alone).
  find_package(PNG REQUIRED)
  surfel_nav_test(test_image test_image.cpp)
  target_link_libraries(test_image PRIVATE surfel_nav_tools_common PNG::PNG)
endif()
# TSan builds: a canary proving that a race in an OpenMP loop is still reported with the stage's OpenMP
# set-up and suppressions (it passes when TSan reports exactly that race, after the race-free parts ran).
if(SURFEL_NAV_SANITIZE MATCHES "thread")
  add_executable(tsan_canary sanitizers/tsan_canary.cpp)
  target_link_libraries(tsan_canary PRIVATE surfel_nav::surfel_nav OpenMP::OpenMP_CXX)
  add_test(NAME TsanCanary.ReportsARaceInAnOpenMpLoop COMMAND tsan_canary)
  set_tests_properties(TsanCanary.ReportsARaceInAnOpenMpLoop PROPERTIES
    PASS_REGULAR_EXPRESSION "race-free parts done.*WARNING: ThreadSanitizer: data race.*racyOpenMpSum"
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/tsan.supp")
endif()
