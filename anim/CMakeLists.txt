# Animations: <animation> declarations of an experiment (animation_spec.h) turned into scenes
# (scene.h) of the cobot (cobot_scene.h) and the arm (arm_scene.h); scenes drawn to pixels with
# Cairo (raster.h) and encoded to MP4 or GIF by an ffmpeg child process (video.h; ffmpeg is a
# run-time dependency, Debian package ffmpeg, found on PATH), or written as an interactive
# three.js page (html.h). Like plot/, linked into programs that get the engine and the blocks
# from elsewhere (libblocksim.so, or the static libraries of a test executable).
add_library(blocksim_anim
  animation_spec.cpp
  scene.cpp
  cobot_scene.cpp
  arm_scene.cpp
  raster.cpp
  video.cpp
  html.cpp
  render.cpp
)
target_include_directories(blocksim_anim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_anim PUBLIC blocksim_engine_headers
  PRIVATE blocksim_warnings)

# Cairo (Debian: libcairo2-dev) for raster.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(blocksim_anim PRIVATE PkgConfig::CAIRO)
