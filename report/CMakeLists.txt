# The conformance report (`blocksim report`): its model (model.h, read from diagrams/report.json),
# the facts files (facts.h), the control analyses beside the figures (analysis.h), the animation
# viewers (animations.h), the children that run and draw (jobs.h) and the page (report.h).
add_library(blocksim_report
  analysis.cpp
  analysis_page.cpp
  animations.cpp
  facts.cpp
  html.cpp
  jobs.cpp
  json_read.cpp
  model.cpp
  report.cpp
)
target_include_directories(blocksim_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_report PUBLIC blocksim_engine_headers PRIVATE blocksim_anim blocksim_warnings)
