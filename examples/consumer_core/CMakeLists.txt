# A downstream project that wants surfel maps only: it asks for the core component and links surfel_nav::core,
# so neither OMPL nor PCL is on its include path (main.cpp checks it).
cmake_minimum_required(VERSION 3.16)
project(surfel_nav_consumer_core LANGUAGES CXX)

find_package(surfel_nav 0.2 REQUIRED COMPONENTS core)

add_executable(surfel_nav_consumer_core main.cpp)
target_link_libraries(surfel_nav_consumer_core PRIVATE surfel_nav::core)
