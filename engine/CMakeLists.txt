add_library(blocksim_engine
  errors.cpp
  block.cpp
  diagram.cpp
  expression.cpp
  attributes.cpp
  registry.cpp
  text.cpp
  quoting.cpp
  xml_loader.cpp
  compile.cpp
  compile_report.cpp
  datasheet.cpp
  layout.cpp
  muparser_support.cpp
  simulation.cpp
  workspace.cpp
  plan.cpp
  jacobian_pattern.cpp
  output.cpp
  parameters.cpp
  sha256.cpp
  run_record.cpp
  reinit.cpp
  metrics.cpp
  file_read.cpp
  huge_pages.cpp
)
target_include_directories(blocksim_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_engine PUBLIC cxx_std_20)
target_link_libraries(blocksim_engine
  PUBLIC blocksim_solvers Eigen3::Eigen
  PRIVATE pugixml::pugixml muparser::muparser Boost::graph blocksim_warnings)
# Boost.Graph's edge iterator trips GCC 12's -Wmaybe-uninitialized inside write_graphviz.
set_source_files_properties(compile_report.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# Version and source commit for the run record (engine/run_record.h), fixed at configure time.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE BLOCKSIM_SOURCE_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE blocksim_git_rc ERROR_QUIET)
if(NOT blocksim_git_rc EQUAL 0 OR BLOCKSIM_SOURCE_COMMIT STREQUAL "")
  set(BLOCKSIM_SOURCE_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    RESULT_VARIABLE blocksim_dirty ERROR_QUIET)
  if(NOT blocksim_dirty EQUAL 0)
    string(APPEND BLOCKSIM_SOURCE_COMMIT "-dirty")
  endif()
endif()
# A generated header (rewritten only when its text changes), so a new commit recompiles only
# run_record.cpp.
configure_file(run_record_version.h.in ${PROJECT_BINARY_DIR}/generated/engine/run_record_version.h @ONLY)
target_include_directories(blocksim_engine PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
