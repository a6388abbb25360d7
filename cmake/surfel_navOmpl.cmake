# OMPL, which surfel_nav::ompl's public headers need; included by the build and by surfel_navConfig.cmake.
# OMPL 1.5's CMake config defines OMPL_INCLUDE_DIRS/OMPL_LIBRARIES only (no imported target): this is the one
# place that wraps them, as the INTERFACE target surfel_nav::ompl_library.
include(CMakeFindDependencyMacro)
find_dependency(ompl)
if(NOT TARGET surfel_nav::ompl_library)
  add_library(surfel_nav::ompl_library INTERFACE IMPORTED)
  set(_surfel_nav_ompl_includes "")
  foreach(_dir IN LISTS OMPL_INCLUDE_DIRS)
    if(_dir AND EXISTS "${_dir}")
      list(APPEND _surfel_nav_ompl_includes "${_dir}")
    endif()
  endforeach()
  set_target_properties(surfel_nav::ompl_library PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_surfel_nav_ompl_includes}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
