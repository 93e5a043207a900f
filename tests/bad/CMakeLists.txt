# The bad-input corpus (format in README.md here): every tests/bad/<class>/<name>.case
# is one ctest test bad.<class>.<name>, run by bad_corpus_runner against the blocksim binary.
# tests/bad/meta/ holds the runner's own tests: cases wrong on purpose, run with --meta against
# bad_corpus_fake, each of which must make the runner report a failure (bad_meta.<name>).

add_library(bad_corpus STATIC bad_case.cpp)
target_include_directories(bad_corpus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bad_corpus PRIVATE blocksim_warnings)

add_executable(bad_corpus_runner run_bad.cpp)
target_link_libraries(bad_corpus_runner PRIVATE bad_corpus blocksim_warnings)
add_executable(bad_corpus_fake fake_blocksim.cpp)
target_link_libraries(bad_corpus_fake PRIVATE blocksim_warnings)
add_dependencies(bad_corpus_runner blocksim bad_corpus_fake)
if(TARGET blocksim_test_plugins)  # plugin/ cases load them
  add_dependencies(bad_corpus_runner blocksim_test_plugins)
endif()

set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

file(GLOB _cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.case)
foreach(_case IN LISTS _cases)
  get_filename_component(_name ${_case} NAME_WE)
  get_filename_component(_dir ${_case} DIRECTORY)
  get_filename_component(_class ${_dir} NAME)
  if(_class STREQUAL "meta")
    set(_test bad_meta.${_name})
    add_test(NAME ${_test}
             COMMAND bad_corpus_runner --meta --blocksim $<TARGET_FILE:bad_corpus_fake>
                     --work ${_work}/meta.${_name} ${_case})
    if(_name MATCHES "^control_")
      set_tests_properties(${_test} PROPERTIES WILL_FAIL TRUE)
    endif()
    set_tests_properties(${_test} PROPERTIES LABELS "bad;bad_meta")
  else()
    set(_test bad.${_class}.${_name})
    add_test(NAME ${_test}
             COMMAND bad_corpus_runner --blocksim $<TARGET_FILE:blocksim>
                     --work ${_work}/${_class}.${_name} ${_case})
    set_tests_properties(${_test} PROPERTIES LABELS "bad")
    if(_class STREQUAL "plugin")  # the test plugins (tests/package/plugins/) by BLOCKSIM_PATH
      set_tests_properties(${_test} PROPERTIES
        ENVIRONMENT "BLOCKSIM_PATH=${PROJECT_BINARY_DIR}/tests/plugins")
    endif()
  endif()
endforeach()
