find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)

add_library(blocksim_test_support STATIC
  support/doctest_main.cpp
  support/tolerances.cpp
  support/block_harness.cpp
  support/run_diagram.cpp
  support/make_block.cpp
  support/shell.cpp
)
target_include_directories(blocksim_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_test_support PUBLIC blocksim_blocks blocksim_engine doctest::doctest)
target_compile_definitions(blocksim_test_support PUBLIC
  BLOCKSIM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  BLOCKSIM_DIAGRAMS_DIR="${PROJECT_SOURCE_DIR}/diagrams"
  BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One executable per area; every doctest case becomes its own ctest test.
function(blocksim_test name)
  file(GLOB sources CONFIGURE_DEPENDS ${ARGN})
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  # Test files repeat helper names in anonymous namespaces: never merged by CMAKE_UNITY_BUILD.
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${name} PRIVATE blocksim_test_support blocksim_blocks blocksim_warnings)
  doctest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

blocksim_test(solver_tests ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*.cpp)
blocksim_test(engine_tests ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
target_link_libraries(engine_tests PRIVATE muparser::muparser)  # expr_tape_test: muparser itself
blocksim_test(concurrency_tests ${CMAKE_CURRENT_SOURCE_DIR}/concurrency/*.cpp)
find_package(Threads REQUIRED)
target_link_libraries(concurrency_tests PRIVATE Threads::Threads blocksim::blocksim)
blocksim_test(block_tests ${CMAKE_CURRENT_SOURCE_DIR}/blocks/*.cpp)
blocksim_test(diagram_tests ${CMAKE_CURRENT_SOURCE_DIR}/diagrams/*.cpp)
blocksim_test(plot_tests ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.cpp)
target_link_libraries(plot_tests PRIVATE blocksim_plot)
blocksim_test(anim_tests ${CMAKE_CURRENT_SOURCE_DIR}/anim/*.cpp)
target_link_libraries(anim_tests PRIVATE blocksim_anim)
blocksim_test(cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
target_compile_definitions(cli_tests PRIVATE BLOCKSIM_EXE="$<TARGET_FILE:blocksim>")
add_dependencies(cli_tests blocksim)
# tests/cli/options_table_test.cpp reads the option table itself (and parses with it).
target_sources(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/options.cpp)
target_link_libraries(cli_tests PRIVATE blocksim_report)  # record_json_test.cpp: the JSON reader
# tests/cli/reference_test.cpp renders the reference itself; completion_test.sh sources the
# completion that cli/CMakeLists.txt writes (target blocksim_man).
target_sources(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/reference.cpp)
add_test(NAME cli.completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/completion_test.sh
  $<TARGET_PROPERTY:blocksim_man,BLOCKSIM_COMPLETION> $<TARGET_FILE:blocksim>)
if(TARGET blocksim_mat)  # tests/cli/lazy_load_test.cpp
  target_compile_definitions(cli_tests PRIVATE BLOCKSIM_MAT_PLUGIN="$<TARGET_FILE:blocksim_mat>")
endif()

add_subdirectory(package)
add_subdirectory(bad)
add_subdirectory(report)
add_subdirectory(anim)
add_subdirectory(docs)  # the doc-test and the history test (tests/docs/README.md)

option(BLOCKSIM_FUZZ "Build the libFuzzer target tests/fuzz (clang only; see scripts/sanitize.sh)" OFF)
if(BLOCKSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(TARGET _blocksim)
  add_subdirectory(python)  # pytest over python/tests
endif()
# The example block of docs/adding-a-block.md, linked as a library block would be.
blocksim_test(example_block_tests ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp
  ${PROJECT_SOURCE_DIR}/examples/blocks/*.cpp)
