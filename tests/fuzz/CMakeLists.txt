# libFuzzer target over load -> compile -> settings -> a bounded run (issue 7). Needs clang;
# scripts/sanitize.sh configures build-san/ with BLOCKSIM_FUZZ=ON, the libraries compiled with
# -fsanitize=...,fuzzer-no-link, and this target linked with -fsanitize=fuzzer.
add_executable(blocksim_fuzz fuzz_diagram.cpp)
target_include_directories(blocksim_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_fuzz PRIVATE blocksim_blocks blocksim_engine blocksim_warnings)
target_compile_definitions(blocksim_fuzz PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(blocksim_fuzz PRIVATE -fsanitize=fuzzer)
