# Installs the built project into a scratch prefix, then configures, builds and runs two downstream
# projects against it with find_package(trav_costmap): a consumer of the core, and the plain C++
# example of the README (the learned pipeline).
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed: ${rc}")
  endif()
endfunction()

function(build_and_run name source_dir)
  run_step("${name} configure" ${CMAKE_COMMAND} -S ${source_dir} -B ${WORK_DIR}/${name}
           -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
  run_step("${name} build" ${CMAKE_COMMAND} --build ${WORK_DIR}/${name})
  run_step("${name} run" ${ARGN})
  message("${name}: ok")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
build_and_run(consumer ${CONSUMER_DIR} ${WORK_DIR}/consumer/consumer)
build_and_run(example ${EXAMPLE_DIR} ${WORK_DIR}/example/predict_costmap ${WEIGHTS} ${WORK_DIR}/example/costmap.png)
