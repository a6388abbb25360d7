# The command-line tools: surfel_nav_scene, surfel_nav_map, surfel_nav_plan. Their shared code (CLI
# conventions, the YAML configuration, JSON, PNG pictures with a built-in bitmap font) is the static library
# surfel_nav_tools_common, linked into each tool. examples/consumer is a separate project (built by the tests
# against the installed package), not a subdirectory.
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

add_library(surfel_nav_tools_common STATIC
  common/cli.cpp
  common/config.cpp
  common/font.cpp
  common/image.cpp
  common/mapping.cpp
  common/output.cpp
  common/progress.cpp
  common/render.cpp
)
target_include_directories(surfel_nav_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(surfel_nav_tools_common
  PUBLIC surfel_nav::surfel_nav CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp ZLIB::ZLIB Threads::Threads)
surfel_nav_warnings(surfel_nav_tools_common)

foreach(tool surfel_nav_scene surfel_nav_map surfel_nav_plan)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE surfel_nav_tools_common)
  surfel_nav_warnings(${tool})
  # Find libsurfel_nav next to the binary once installed (bin/../lib).
  set_target_properties(${tool} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endforeach()

install(TARGETS surfel_nav_scene surfel_nav_map surfel_nav_plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
