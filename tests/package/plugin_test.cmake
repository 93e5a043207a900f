# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DTEST_PLUGINS=DIR [-DPYTHON=python3
#       -DPYTHON_DIR=...] -P plugin_test.cmake
# Install the build tree into a temporary prefix, build examples/plugin against it, run its
# diagram with the installed blocksim (--plugin and <plugin file>), check the CSV against the
# closed form (plugin_check.py), the datasheet of `blocksim blocks --plugin`, the run record and
# rerun with a changed plugin, and the run from the installed Python module.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
function(fails what expect)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${expect}")
    message(FATAL_ERROR "${what}: expected a failure with '${expect}', got ${rc}:\n${out}\n${err}")
  endif()
endfunction()
set(P ${WORK_DIR}/prefix)
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${P})
foreach(f lib/libblocksim.so lib/cmake/blocksim/blocksimPlugin.cmake
          lib/cmake/blocksim/plugin_entry.cpp include/blocksim/engine/model/version.h
          include/blocksim/engine/loading/plugin_abi.h)
  if(NOT EXISTS ${P}/${f})
    message(FATAL_ERROR "the install tree lacks ${f}")
  endif()
endforeach()
set(B ${WORK_DIR}/build)
run("configure examples/plugin" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/plugin -B ${B}
    -DCMAKE_PREFIX_PATH=${P} -DCMAKE_BUILD_TYPE=Release)
run("build examples/plugin" ${CMAKE_COMMAND} --build ${B})
set(SO ${B}/libroboblocks.so)
set(XML ${SOURCE_DIR}/examples/plugin/motor_friction.xml)
set(EXE ${P}/bin/blocksim)
find_program(PY3 NAMES python3)
if(NOT PY3)
  message(FATAL_ERROR "python3 is needed to check the CSV against the closed form")
endif()

# --plugin FILE
run("blocksim run --plugin" ${EXE} run ${XML} --plugin ${SO} --out ${WORK_DIR}/cli --quiet)
run("closed form (--plugin)" ${PY3} ${SOURCE_DIR}/tests/package/plugin_check.py csv
    ${WORK_DIR}/cli/motor_friction.csv)
message(STATUS "--plugin: ${last_out}")
# <plugin file="..."/>: the same diagram beside the plugin, loading it itself
file(READ ${XML} text)
string(REPLACE "  <param name=\"U\"" "  <plugin file=\"libroboblocks.so\"/>\n  <param name=\"U\"" text "${text}")
file(WRITE ${B}/motor_friction.xml "${text}")
run("blocksim run with <plugin>" ${EXE} run ${B}/motor_friction.xml --out ${WORK_DIR}/element --quiet)
run("the same CSV" ${CMAKE_COMMAND} -E compare_files ${WORK_DIR}/cli/motor_friction.csv
    ${WORK_DIR}/element/motor_friction.csv)
# the datasheet
run("blocksim blocks --plugin" ${EXE} blocks --plugin ${SO} DcMotorSpeed)
foreach(want "DcMotorSpeed \\(robotics\\)" "tau w' = K u - w" "rad/\\(V s\\)" "mechanical time constant")
  if(NOT last_out MATCHES "${want}")
    message(FATAL_ERROR "blocksim blocks --plugin ... DcMotorSpeed lacks '${want}':\n${last_out}")
  endif()
endforeach()
fails("blocksim blocks DcMotorSpeed without the plugin" "unknown block type 'DcMotorSpeed'"
      ${EXE} blocks DcMotorSpeed)
# the record lists the plugin; rerun loads it again, and refuses it once it changed
file(READ ${WORK_DIR}/cli/motor_friction.json record)
file(SHA256 ${SO} sha)
if(NOT record MATCHES "\"plugins\": \\[\n    {\"file\": \"[^\"]*libroboblocks.so\", \"path\": \"[^\"]*libroboblocks.so\", \"sha256\": \"${sha}\"}")
  message(FATAL_ERROR "the run record does not list the plugin with its sha256 ${sha}:\n${record}")
endif()
file(MAKE_DIRECTORY ${WORK_DIR}/changing)
file(COPY ${SO} DESTINATION ${WORK_DIR}/changing)
run("run with a copy" ${EXE} run ${XML} --plugin ${WORK_DIR}/changing/libroboblocks.so
    --out ${WORK_DIR}/changing/out --quiet)
run("rerun" ${EXE} rerun ${WORK_DIR}/changing/out/motor_friction.json --out ${WORK_DIR}/changing/again --quiet)
run("the rerun's CSV" ${CMAKE_COMMAND} -E compare_files ${WORK_DIR}/cli/motor_friction.csv
    ${WORK_DIR}/changing/again/motor_friction.csv)
file(COPY_FILE ${TEST_PLUGINS}/libblocksim_test_throwing.so ${WORK_DIR}/changing/libroboblocks.so)
fails("rerun with a changed plugin" "rerun: block plugin [^\n]*libroboblocks.so changed since the run"
      ${EXE} rerun ${WORK_DIR}/changing/out/motor_friction.json --out ${WORK_DIR}/changing/refused --quiet)
if(EXISTS ${WORK_DIR}/changing/refused/motor_friction.csv)
  message(FATAL_ERROR "the refused rerun wrote a CSV")
endif()
# Python, with the installed module
if(PYTHON)
  run("Python plugins=" ${CMAKE_COMMAND} -E env PYTHONPATH=${P}/${PYTHON_DIR} ${PYTHON}
      ${SOURCE_DIR}/tests/package/plugin_check.py python ${XML} ${SO})
  message(STATUS "${last_out}")
endif()
