// A shared library that is no beliefbench plugin: it has no entry point.
extern "C" __attribute__((visibility("default"))) int bb_test_not_a_plugin() { return 42; }
