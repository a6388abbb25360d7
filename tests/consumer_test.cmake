# Installs surfel_nav into a temporary prefix, builds a downstream project (SOURCE_DIR) against it with
# find_package(surfel_nav) and runs it. MODE "full": examples/consumer, from a PCL cloud it writes to a plan;
# MODE "core": examples/consumer_core, the map core alone (no OMPL or PCL on its include path). Fails on any
# error.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
if(MODE STREQUAL "core")
  run(${WORK_DIR}/build/surfel_nav_consumer_core ${WORK_DIR}/ramp.surfels)
else()
  run(${WORK_DIR}/build/surfel_nav_consumer --make-cloud ${WORK_DIR}/cloud.pcd)
  string(STRIP "${run_output}" query)
  separate_arguments(query UNIX_COMMAND "${query}")
  run(${WORK_DIR}/build/surfel_nav_consumer ${WORK_DIR}/cloud.pcd ${query})
endif()
