# Animations of a run (scene.h): the interactive three.js viewer page (html.h).
add_library(blocksim_anim
  html.cpp
)
target_include_directories(blocksim_anim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_anim PUBLIC blocksim_engine_headers PRIVATE blocksim_warnings)
