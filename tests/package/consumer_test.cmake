# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P consumer_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
foreach(f include/blocksim/blocksim/blocksim.h include/blocksim/engine/model/diagram.h
          lib/cmake/blocksim/blocksimConfig.cmake lib/cmake/blocksim/blocksimTargets.cmake)
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "the install tree lacks ${f}")
  endif()
endforeach()
# The .mat writer plugin (engine/output/mat_plugin/mat_plugin.h) is found from the installed command.
if(EXISTS ${BUILD_DIR}/blocksim_mat.so)
  run("blocksim --format mat from the install tree" ${WORK_DIR}/prefix/bin/blocksim run
      ${SOURCE_DIR}/diagrams/demo/van_der_pol.xml --t-end 1 --format mat --quiet --out ${WORK_DIR}/mat)
  if(NOT EXISTS ${WORK_DIR}/mat/van_der_pol.mat)
    message(FATAL_ERROR "the installed blocksim wrote no ${WORK_DIR}/mat/van_der_pol.mat")
  endif()
endif()
run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer
    -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run the consumer" ${WORK_DIR}/build/consumer
    ${SOURCE_DIR}/diagrams/cobot/exp_5_3_line_free_resize.xml)
# dl = 0.04 (set by the consumer): l1 rises from l0 = 0.2 m to 0.2 + 0.04 m at most.
if(NOT last_out MATCHES "completed 1, 201 rows, l1 in \\[0\\.2, 0\\.24")
  message(FATAL_ERROR "unexpected consumer output: ${last_out}")
endif()
message(STATUS "${last_out}")
