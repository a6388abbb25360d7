# A complete downstream project: the README's "use it from your own CMake project" example.
cmake_minimum_required(VERSION 3.16)
project(surfel_nav_consumer LANGUAGES CXX)

find_package(surfel_nav 0.1 REQUIRED)

add_executable(surfel_nav_consumer main.cpp)
target_link_libraries(surfel_nav_consumer PRIVATE surfel_nav::surfel_nav)
