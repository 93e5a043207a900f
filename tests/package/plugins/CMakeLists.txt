# Test plugins of the build tree, built by blocksim_add_block_library as an installed package's
# user would (cmake/blocksimPlugin.cmake) into build/tests/plugins/: the bad-input corpus
# (tests/bad/plugin/, which finds them through BLOCKSIM_PATH) and the package test use them.
# (blocksim_add_block_library: the top-level CMakeLists.txt includes cmake/blocksimPlugin.cmake.)
# A block that throws in its constructor, calc or derivatives; the same source again (two
# plugins declaring one type); a plugin that claims another blocksim version; one that shadows
# a built-in type; a shared object without the entry point.
blocksim_add_block_library(blocksim_test_throwing SOURCES throwing.cpp)
blocksim_add_block_library(blocksim_test_twin SOURCES throwing.cpp)
blocksim_add_block_library(blocksim_test_old_version SOURCES throwing.cpp)
target_compile_definitions(blocksim_test_old_version PRIVATE BLOCKSIM_PLUGIN_TEST_VERSION="0.0.9")
blocksim_add_block_library(blocksim_test_shadow SOURCES shadow.cpp)
add_library(blocksim_test_no_entry MODULE no_entry.cpp)
set(_plugins blocksim_test_throwing blocksim_test_twin blocksim_test_old_version
  blocksim_test_shadow blocksim_test_no_entry)
set_target_properties(${_plugins} PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/plugins)
add_custom_target(blocksim_test_plugins)
add_dependencies(blocksim_test_plugins ${_plugins})
