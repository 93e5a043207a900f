add_library(blocksim_engine
  errors.cpp
  block.cpp
  diagram.cpp
  expression.cpp
  attributes.cpp
  registry.cpp
  xml_loader.cpp
  compile.cpp
  compile_report.cpp
  layout.cpp
  muparser_support.cpp
  simulation.cpp
  jacobian_pattern.cpp
  output.cpp
)
target_include_directories(blocksim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_engine
  PUBLIC blocksim_solvers Eigen3::Eigen
  PRIVATE pugixml::pugixml muparser::muparser Boost::graph blocksim_warnings)
# Boost.Graph's edge iterator trips GCC 12's -Wmaybe-uninitialized inside write_graphviz.
set_source_files_properties(compile_report.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
