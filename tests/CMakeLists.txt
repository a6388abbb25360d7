find_package(GTest REQUIRED)
include(GoogleTest)

function(surfel_nav_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE surfel_nav::surfel_nav GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

surfel_nav_test(test_cost_critics test_cost_critics.cpp)
surfel_nav_test(test_surfel_map test_surfel_map.cpp)
surfel_nav_test(test_bad_input test_bad_input.cpp)
surfel_nav_test(test_cloud_readers test_cloud_readers.cpp)

# PCL adapter and file reading: the only test that needs PCL headers.
surfel_nav_test(test_pcl_adapter test_pcl_adapter.cpp)
target_include_directories(test_pcl_adapter PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(test_pcl_adapter PRIVATE ${PCL_LIBRARIES})

# Consumer test (as OMPL's tests/cmake_export): install into a temporary prefix, build examples/consumer
# against it with find_package(surfel_nav), and run it on a cloud.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCLOUD=${CMAKE_CURRENT_BINARY_DIR}/consumer/cloud.ply
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 900)

surfel_nav_test(test_elevation_state_space test_elevation_state_space.cpp)
surfel_nav_test(test_planning test_planning.cpp)
