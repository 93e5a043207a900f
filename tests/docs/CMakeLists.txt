# The doc-test (tests/docs/README.md): ctest docs.<page> runs every fenced block of README.md
# and of each hand-written page of docs/ (docs/blocks.md, docs/cli.md and docs/python.md are
# generated and checked by their own tests); docs.meta.<name> runs a page that is broken on
# purpose and must fail; docs.history greps the tracked files for development history.
# The pages' Python examples need the module: without it there are no docs.<page> tests.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  return()
endif()
set(_doc_test ${CMAKE_CURRENT_SOURCE_DIR}/doc_test.py)
set(_doc_generated blocks.md cli.md python.md)

if(TARGET _blocksim)
  file(GLOB _doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
  list(PREPEND _doc_pages ${PROJECT_SOURCE_DIR}/README.md)
  foreach(page IN LISTS _doc_pages)
    get_filename_component(_name ${page} NAME)
    get_filename_component(_stem ${page} NAME_WE)
    if(_name IN_LIST _doc_generated)
      continue()
    endif()
    if(page STREQUAL "${PROJECT_SOURCE_DIR}/docs/README.md")
      set(_stem index)  # docs.README is the top-level README
    endif()
    add_test(NAME docs.${_stem}
      COMMAND ${Python3_EXECUTABLE} ${_doc_test} --blocksim $<TARGET_FILE:blocksim>
              --pythonpath ${PROJECT_BINARY_DIR}/python --python ${Python3_EXECUTABLE}
              --source ${PROJECT_SOURCE_DIR} ${page})
    set_tests_properties(docs.${_stem} PROPERTIES LABELS docs TIMEOUT 300)
  endforeach()

  file(GLOB _doc_meta CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meta/*.md)
  foreach(page IN LISTS _doc_meta)
    get_filename_component(_stem ${page} NAME_WE)
    add_test(NAME docs.meta.${_stem}
      COMMAND ${Python3_EXECUTABLE} ${_doc_test} --blocksim $<TARGET_FILE:blocksim>
              --pythonpath ${PROJECT_BINARY_DIR}/python --python ${Python3_EXECUTABLE}
              --source ${PROJECT_SOURCE_DIR} --expect-fail ${page})
    set_tests_properties(docs.meta.${_stem} PROPERTIES LABELS docs TIMEOUT 120)
  endforeach()
endif()

add_test(NAME docs.history
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/history_test.py ${PROJECT_SOURCE_DIR})
# 77: not a git checkout (a source tarball): nothing to list.
set_tests_properties(docs.history PROPERTIES LABELS docs SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME docs.history.meta
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/history_test.py --self-test)
set_tests_properties(docs.history.meta PROPERTIES LABELS docs TIMEOUT 60)
# Every relative link of README.md, docs/, bench/README.md leads to a file (and heading).
add_test(NAME docs.links
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/links_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links PROPERTIES LABELS docs TIMEOUT 60)
add_test(NAME docs.links.meta
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/links_test.py --self-test)
set_tests_properties(docs.links.meta PROPERTIES LABELS docs TIMEOUT 60)
