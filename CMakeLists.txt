cmake_minimum_required(VERSION 3.16)
# C is enabled because Debian's PCL config pulls in VTK, whose config needs MPI::MPI_C.
project(surfel_nav VERSION 0.1.0 LANGUAGES C CXX)

option(SURFEL_NAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SURFEL_NAV_BUILD_EXAMPLES "Build the example command-line tools" ON)
option(SURFEL_NAV_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SURFEL_NAV_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(surfel_navDependencies)   # Eigen, OMPL (wrapped as surfel_nav::ompl)
include(Sanitizers)               # SURFEL_NAV_SANITIZE, fuzzer instrumentation: surfel_nav_instrument()

# PCL is private: public headers only forward-declare pcl::PointCloud.
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters sample_consensus segmentation kdtree)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED)

add_library(surfel_nav SHARED
  src/map/column_grid.cpp
  src/map/large_buffer.cpp
  src/map/plane_fit.cpp
  src/map/surface_layers.cpp
  src/map/cost_critics.cpp
  src/map/surfel_map.cpp
  src/map/surfel_map_queries.cpp
  src/map/surfel_map_io.cpp
  src/map/preprocess.cpp
  src/map/preprocess_api.cpp
  src/io/atomic_file.cpp
  src/io/cloud_io.cpp
  src/io/pcd_reader.cpp
  src/io/ply_reader.cpp
  src/pcl/from_pcl.cpp
  src/scenes/scenes.cpp
  src/ompl/robot_model.cpp
  src/ompl/traversability.cpp
  src/ompl/dubins_space.cpp
  src/ompl/elevation_state_space.cpp
  src/ompl/surfel_samplers.cpp
  src/ompl/surfel_validity.cpp
  src/ompl/surfel_cost_objective.cpp
  src/ompl/planning.cpp
)
add_library(surfel_nav::surfel_nav ALIAS surfel_nav)
target_compile_features(surfel_nav PUBLIC cxx_std_17)
set_target_properties(surfel_nav PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET default EXPORT_NAME surfel_nav)
target_include_directories(surfel_nav PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(surfel_nav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PCL_INCLUDE_DIRS})
target_compile_definitions(surfel_nav PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(surfel_nav
  PUBLIC Eigen3::Eigen surfel_nav::ompl
  PRIVATE ${PCL_LIBRARIES} OpenMP::OpenMP_CXX nanoflann::nanoflann)
target_compile_options(surfel_nav PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
surfel_nav_instrument(surfel_nav)

install(TARGETS surfel_nav EXPORT surfel_navTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/surfel_nav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SURFEL_NAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/surfel_nav)
install(EXPORT surfel_navTargets NAMESPACE surfel_nav:: DESTINATION ${SURFEL_NAV_CMAKE_DIR})
export(EXPORT surfel_navTargets NAMESPACE surfel_nav:: FILE ${CMAKE_CURRENT_BINARY_DIR}/surfel_navTargets.cmake)
configure_package_config_file(cmake/surfel_navConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/surfel_navConfig.cmake INSTALL_DESTINATION ${SURFEL_NAV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/surfel_navConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/surfel_navConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/surfel_navConfigVersion.cmake
  cmake/surfel_navDependencies.cmake
  DESTINATION ${SURFEL_NAV_CMAKE_DIR})

if(SURFEL_NAV_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SURFEL_NAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SURFEL_NAV_BUILD_TESTS OR SURFEL_NAV_BUILD_FUZZERS)
  enable_testing()
endif()
if(SURFEL_NAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SURFEL_NAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
