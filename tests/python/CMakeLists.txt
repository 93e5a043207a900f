# All of python/tests as one ctest test; pytest's exit 5 ("no tests collected") fails it too.
add_test(NAME python_tests
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
          BLOCKSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} BLOCKSIM_EXE=$<TARGET_FILE:blocksim>
          BLOCKSIM_BUILD_DIR=${PROJECT_BINARY_DIR} BLOCKSIM_PYTHON_INSTALL_DIR=${BLOCKSIM_PYTHON_INSTALL_DIR}
          ${Python3_EXECUTABLE} -m pytest ${PROJECT_SOURCE_DIR}/python/tests -q -p no:cacheprovider
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 900)
