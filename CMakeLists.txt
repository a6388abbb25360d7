cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
# C is enabled because Debian's PCL config pulls in VTK, whose config needs MPI::MPI_C.
project(surfel_nav VERSION 0.2.0 LANGUAGES C CXX)

# Everything but the library defaults to ON only when surfel_nav is the top-level project: a parent project
# (add_subdirectory, FetchContent) gets the libraries alone.
option(SURFEL_NAV_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SURFEL_NAV_BUILD_EXAMPLES "Build the example command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(SURFEL_NAV_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SURFEL_NAV_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)
option(SURFEL_NAV_WITH_PCL "Build the PCL adapter surfel_nav::pcl (needs PCL common)" ON)
option(SURFEL_NAV_WITH_OMPL "Build the OMPL layer surfel_nav::ompl (needs OMPL)" ON)
option(BUILD_SHARED_LIBS "Build the libraries shared (static: OFF)" ON)
option(SURFEL_NAV_WERROR "Treat compiler warnings as errors (scripts/build and scripts/test turn it on)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(GenerateExportHeader)
include(Sanitizers)               # SURFEL_NAV_SANITIZE, fuzzer instrumentation: surfel_nav_instrument()

find_package(Eigen3 3.3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED)
if(SURFEL_NAV_WITH_OMPL)
  include(surfel_navOmpl)         # OMPL, wrapped as the imported target surfel_nav::ompl_library
endif()
# The library needs PCL's headers only (pcl/point_cloud.h for the adapter); the tests and benchmarks need
# more of PCL, found in their own directories.
if(SURFEL_NAV_WITH_PCL)
  find_package(PCL 1.10 REQUIRED COMPONENTS common)
endif()

# Generated headers: version.hpp and one export.hpp per library.
set(SURFEL_NAV_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${SURFEL_NAV_GENERATED_INCLUDE_DIR}/surfel_nav/version.hpp @ONLY)

# Warnings of every target of this project (and, with SURFEL_NAV_WERROR, as errors).
function(surfel_nav_warnings target)
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter
                                           $<$<BOOL:${SURFEL_NAV_WERROR}>:-Werror>>)
endfunction()

# surfel_nav_library(TARGET COMPONENT HEADER_DIR SOURCES...): one layer of the library, exported as
# surfel_nav::COMPONENT, with hidden visibility and its export macro SURFEL_NAV_<COMPONENT>_EXPORT in the
# generated header surfel_nav/HEADER_DIR/export.hpp.
set(SURFEL_NAV_COMPONENTS "")
function(surfel_nav_library target component header_dir)
  add_library(${target} ${ARGN})
  add_library(surfel_nav::${component} ALIAS ${target})
  string(TOUPPER ${component} upper)
  generate_export_header(${target} BASE_NAME surfel_nav_${component}
    EXPORT_MACRO_NAME SURFEL_NAV_${upper}_EXPORT
    EXPORT_FILE_NAME ${SURFEL_NAV_GENERATED_INCLUDE_DIR}/surfel_nav/${header_dir}/export.hpp)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME ${component}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${SURFEL_NAV_GENERATED_INCLUDE_DIR}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  surfel_nav_warnings(${target})
  surfel_nav_instrument(${target})
  set(SURFEL_NAV_COMPONENTS ${SURFEL_NAV_COMPONENTS} ${component} PARENT_SCOPE)
endfunction()

# The map core: surfels, critics, the map and its queries, the robot's view of it, files. Eigen only in its
# interface; OpenMP and nanoflann inside.
surfel_nav_library(surfel_nav_core core map
  src/map/build_stages.cpp
  src/map/column_grid.cpp
  src/map/cost_critics.cpp
  src/map/large_buffer.cpp
  src/map/occupant_lanes.cpp
  src/map/parameters.cpp
  src/map/plane_fit.cpp
  src/map/preprocess.cpp
  src/map/preprocess_api.cpp
  src/map/robot_model.cpp
  src/map/surface_layers.cpp
  src/map/surfel_map.cpp
  src/map/surfel_map_params.cpp
  src/map/surfel_map_queries.cpp
  src/map/traversability.cpp
  src/io/atomic_file.cpp
  src/io/checksum.cpp
  src/io/cloud_io.cpp
  src/io/map_io.cpp
  src/io/pcd_reader.cpp
  src/io/ply_reader.cpp
)
target_link_libraries(surfel_nav_core PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX nanoflann::nanoflann)
surfel_nav_fuzz_numeric_sources(src/map/build_stages.cpp src/map/column_grid.cpp src/map/cost_critics.cpp
  src/map/plane_fit.cpp src/map/preprocess.cpp src/map/surface_layers.cpp)

# The synthetic scenes (the tools' and the tests' clouds).
surfel_nav_library(surfel_nav_scenes scenes scenes src/scenes/scenes.cpp)
target_link_libraries(surfel_nav_scenes PUBLIC surfel_nav_core)

# The PCL adapter: pcl::PointCloud<PointT> in, a map out; PCL's headers inside only.
if(SURFEL_NAV_WITH_PCL)
  surfel_nav_library(surfel_nav_pcl pcl pcl src/pcl/from_pcl.cpp)
  target_include_directories(surfel_nav_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(surfel_nav_pcl PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(surfel_nav_pcl PUBLIC surfel_nav_core PRIVATE ${PCL_COMMON_LIBRARIES})
endif()

# The OMPL layer: state space, samplers, validity, objectives, the planner front end.
if(SURFEL_NAV_WITH_OMPL)
  surfel_nav_library(surfel_nav_ompl ompl ompl
    src/ompl/dubins_space.cpp
    src/ompl/elevation_state_space.cpp
    src/ompl/planner_parameters.cpp
    src/ompl/planning.cpp
    src/ompl/surfel_cost_objective.cpp
    src/ompl/surfel_goal.cpp
    src/ompl/route_guide.cpp
    src/ompl/surfel_samplers.cpp
    src/ompl/surfel_validity.cpp
  )
  target_link_libraries(surfel_nav_ompl PUBLIC surfel_nav_core surfel_nav::ompl_library)
endif()

# The umbrella: every layer built, so that `target_link_libraries(... surfel_nav::surfel_nav)` keeps working.
add_library(surfel_nav INTERFACE)
add_library(surfel_nav::surfel_nav ALIAS surfel_nav)
set_target_properties(surfel_nav PROPERTIES EXPORT_NAME surfel_nav)
foreach(component IN LISTS SURFEL_NAV_COMPONENTS)
  target_link_libraries(surfel_nav INTERFACE surfel_nav_${component})
endforeach()

set(SURFEL_NAV_TARGETS surfel_nav)
foreach(component IN LISTS SURFEL_NAV_COMPONENTS)
  list(APPEND SURFEL_NAV_TARGETS surfel_nav_${component})
endforeach()
install(TARGETS ${SURFEL_NAV_TARGETS} EXPORT surfel_navTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/surfel_nav ${SURFEL_NAV_GENERATED_INCLUDE_DIR}/surfel_nav
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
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
  cmake/surfel_navOmpl.cmake
  DESTINATION ${SURFEL_NAV_CMAKE_DIR})

# Tests, examples, benchmarks and fuzzers (CTest's BUILD_TESTING gates the tests too).
if(SURFEL_NAV_BUILD_TESTS OR SURFEL_NAV_BUILD_FUZZERS OR SURFEL_NAV_BUILD_BENCHMARKS)
  include(CTest)
endif()
if((SURFEL_NAV_BUILD_TESTS OR SURFEL_NAV_BUILD_EXAMPLES OR SURFEL_NAV_BUILD_BENCHMARKS) AND
   NOT (SURFEL_NAV_WITH_PCL AND SURFEL_NAV_WITH_OMPL))
  message(FATAL_ERROR "the tests, examples and benchmarks need SURFEL_NAV_WITH_PCL and SURFEL_NAV_WITH_OMPL")
endif()
if(SURFEL_NAV_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SURFEL_NAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SURFEL_NAV_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(SURFEL_NAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
