# Animations: <animation> declarations of an experiment (animation_spec.h) turned into scenes
# (scene.h) of the cobot (cobot_scene.h) and the arm (arm_scene.h). Like plot/, linked into
# programs that get the engine and the blocks from elsewhere (libblocksim.so, or the static
# libraries of a test executable).
add_library(blocksim_anim
  animation_spec.cpp
  cobot_scene.cpp
  arm_scene.cpp
)
target_include_directories(blocksim_anim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_anim PUBLIC blocksim_engine_headers
  PRIVATE blocksim_warnings)
