// Test "plugin": a shared object that is no blocksim plugin (no entry point, no ABI record).
extern "C" __attribute__((visibility("default"))) int blocksim_test_not_a_plugin() { return 1; }
