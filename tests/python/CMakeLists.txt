# All of python/tests as one ctest test; pytest's exit 5 ("no tests collected") fails it too.
add_test(NAME python_tests
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
          BLOCKSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} BLOCKSIM_EXE=$<TARGET_FILE:blocksim>
          ${Python3_EXECUTABLE} -m pytest ${PROJECT_SOURCE_DIR}/python/tests -q -p no:cacheprovider
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
