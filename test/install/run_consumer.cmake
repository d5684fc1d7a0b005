# Installs the built project into a scratch prefix, checks that the installed tree has one package
# config, then configures, builds and runs two downstream projects against it with
# find_package(trav_costmap): a consumer of the core alone, on a machine view without yaml-cpp and
# urdfdom (find_package of either, if the config asked for one, is refused: CMAKE_DISABLE_FIND_PACKAGE),
# and the plain C++ example of the README (the learned pipeline, every part).
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed: ${rc}")
  endif()
endfunction()

# build_and_run(<name> <source dir> CONFIGURE <cmake options>... RUN <command>...)
function(build_and_run name source_dir)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "" "CONFIGURE;RUN")
  run_step("${name} configure" ${CMAKE_COMMAND} -S ${source_dir} -B ${WORK_DIR}/${name}
           -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release ${ARG_CONFIGURE})
  run_step("${name} build" ${CMAKE_COMMAND} --build ${WORK_DIR}/${name})
  run_step("${name} run" ${ARG_RUN})
  message("${name}: ok")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
file(GLOB_RECURSE configs ${WORK_DIR}/prefix/*trav_costmapConfig.cmake ${WORK_DIR}/prefix/*trav_costmap-config.cmake)
list(LENGTH configs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "the installed tree must hold one trav_costmap package config, it holds ${n}: ${configs}")
endif()
message("one package config: ${configs}")
build_and_run(consumer ${CONSUMER_DIR}
  CONFIGURE -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=TRUE
  RUN ${WORK_DIR}/consumer/consumer)
build_and_run(example ${EXAMPLE_DIR}
  RUN ${WORK_DIR}/example/predict_costmap ${WEIGHTS} ${WORK_DIR}/example/costmap.png)
