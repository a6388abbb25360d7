# A complete downstream project: the README's "use it from your own CMake project" example, from a
# pcl::PointCloud to a path.
cmake_minimum_required(VERSION 3.16)
project(surfel_nav_consumer LANGUAGES C CXX)  # C: Debian's PCL config pulls in VTK, which needs it

find_package(surfel_nav 0.2 REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io)

add_executable(surfel_nav_consumer main.cpp)
target_include_directories(surfel_nav_consumer PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(surfel_nav_consumer PRIVATE surfel_nav::surfel_nav ${PCL_LIBRARIES})
