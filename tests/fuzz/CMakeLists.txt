# libFuzzer target over load -> compile -> settings -> a bounded run. Needs clang;
# scripts/sanitize.sh configures build-san/ with BLOCKSIM_FUZZ=ON, the libraries compiled with
# -fsanitize=...,fuzzer-no-link, and this target linked with -fsanitize=fuzzer.
add_executable(blocksim_fuzz fuzz_diagram.cpp)
target_include_directories(blocksim_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_fuzz PRIVATE blocksim_blocks blocksim_engine blocksim_warnings)
target_compile_definitions(blocksim_fuzz PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(blocksim_fuzz PRIVATE -fsanitize=fuzzer)

# The JSON reader (run records, facts files, shard records: report/json_read.h) and the metric
# parser (engine/output/metrics.h) on their own, each with its dictionary (json.dict, metric.dict).
add_executable(blocksim_fuzz_json fuzz_json.cpp ${PROJECT_SOURCE_DIR}/report/json_read.cpp)
target_include_directories(blocksim_fuzz_json PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_fuzz_json PRIVATE blocksim_engine blocksim_warnings)
target_link_options(blocksim_fuzz_json PRIVATE -fsanitize=fuzzer)
add_executable(blocksim_fuzz_metric fuzz_metric.cpp)
target_include_directories(blocksim_fuzz_metric PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_fuzz_metric PRIVATE blocksim_engine blocksim_warnings)
target_link_options(blocksim_fuzz_metric PRIVATE -fsanitize=fuzzer)
