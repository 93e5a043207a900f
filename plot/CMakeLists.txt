# Figure rendering: <figure> declarations of an experiment (figure.h) drawn with gnuplot
# (gnuplot.h). gnuplot itself is a run-time dependency (Debian: gnuplot-nox), found on PATH.
add_library(blocksim_plot
  figure.cpp
  figure_parse.cpp
  figure_expr.cpp
  gnuplot.cpp
  overlay.cpp
  bode.cpp
)
target_include_directories(blocksim_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_plot PUBLIC blocksim_engine_headers PRIVATE blocksim_warnings)
