file(GLOB BLOCKSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BLOCKSIM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE blocksim_blocks blocksim_engine blocksim_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
target_compile_definitions(bench_params PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(bench_threads PRIVATE Threads::Threads)
target_compile_definitions(bench_threads PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(bench_vdp PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BLOCKSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_vdp blocksim)
# bench_transport_delay drives the block alone through the test harness for its history size.
target_sources(bench_transport_delay PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/block_harness.cpp)
# bench_animation renders a cobot run through anim::render (anim/render.h).
target_link_libraries(bench_animation PRIVATE blocksim_anim)
