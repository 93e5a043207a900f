add_library(blocksim_engine
  infra/errors.cpp
  model/block.cpp
  model/diagram.cpp
  loading/expression.cpp
  loading/attributes.cpp
  loading/create_block.cpp
  model/registry.cpp
  infra/text.cpp
  infra/suggest.cpp
  infra/quoting.cpp
  loading/xml_loader.cpp
  loading/xml_loader_source.cpp
  loading/xml_loader_params.cpp
  loading/xml_loader_elements.cpp
  loading/xml_loader_subsystems.cpp
  loading/conditional.cpp
  compiling/compile.cpp
  compiling/compile_flatten.cpp
  compiling/compile_connect.cpp
  compiling/compile_sizes.cpp
  compiling/compile_layout.cpp
  compiling/compile_rates.cpp
  compiling/compile_order.cpp
  compiling/compile_logs.cpp
  compiling/compile_report.cpp
  loading/datasheet.cpp
  compiling/layout.cpp
  loading/muparser_support.cpp
  running/simulation.cpp
  running/settings.cpp
  running/time_grid.cpp
  running/row_writer.cpp
  running/failure_report.cpp
  running/workspace.cpp
  analysis/linearize.cpp
  analysis/trim.cpp
  analysis/linearize_compose.cpp
  compiling/plan.cpp
  compiling/jacobian_pattern.cpp
  output/output.cpp
  output/mat_output.cpp
  loading/parameters.cpp
  infra/sha256.cpp
  output/run_record.cpp
  compiling/reinit.cpp
  output/metrics.cpp
  infra/file_read.cpp
  infra/huge_pages.cpp
  infra/shared_object.cpp
  infra/lti.cpp
  loading/plugins.cpp
)
# The .mat writer plugin and its host side's settings (output/mat_plugin/CMakeLists.txt).
add_subdirectory(output/mat_plugin)
target_include_directories(blocksim_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_engine PUBLIC cxx_std_20)
target_link_libraries(blocksim_engine
  PUBLIC blocksim_solvers Eigen3::Eigen
  PRIVATE pugixml::pugixml muparser::muparser Boost::graph blocksim_warnings ${CMAKE_DL_LIBS})
# Operating points (analysis/trim.cpp): KINSOL, from the same SUNDIALS as CVODE.
target_link_libraries(blocksim_engine PRIVATE SUNDIALS::kinsol_shared)
# Boost.Graph's edge iterator trips GCC 12's -Wmaybe-uninitialized inside write_graphviz.
set_source_files_properties(compiling/compile_report.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# GCC 12 sees a maybe-uninitialized value inside Eigen's triangular product (Hessenberg's Q).
set_source_files_properties(infra/lti.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# The installed diagrams (engine::installed_diagrams_dir, engine/loading/xml_loader.h): DATADIR/
# blocksim/diagrams relative to LIBDIR, where libblocksim.so is installed (cmake/install.cmake).
include(GNUInstallDirs)
file(RELATIVE_PATH _blocksim_diagrams_reldir ${CMAKE_INSTALL_FULL_LIBDIR}
  ${CMAKE_INSTALL_FULL_DATADIR}/blocksim/diagrams)
set_source_files_properties(loading/xml_loader_source.cpp PROPERTIES COMPILE_DEFINITIONS
  "BLOCKSIM_DIAGRAMS_RELDIR=\"${_blocksim_diagrams_reldir}\"")

# Version and source commit for the run record (engine/output/run_record.h), fixed at configure time.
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
configure_file(output/run_record_version.h.in ${PROJECT_BINARY_DIR}/generated/engine/output/run_record_version.h @ONLY)
# The version a block plugin is built against (engine/model/plugin_abi.h), installed with the
# headers (cmake/install.cmake).
configure_file(model/version.h.in ${PROJECT_BINARY_DIR}/generated/engine/model/version.h @ONLY)
target_include_directories(blocksim_engine PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)

# The engine's usage requirements without its code: for the static libraries linked only into
# programs that get the engine from elsewhere (plot/ and report/ into the blocksim command,
# which links libblocksim.so; into test executables, which link the static engine).
add_library(blocksim_engine_headers INTERFACE)
target_include_directories(blocksim_engine_headers INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(blocksim_engine_headers INTERFACE cxx_std_20)
target_link_libraries(blocksim_engine_headers INTERFACE Eigen3::Eigen
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared)
