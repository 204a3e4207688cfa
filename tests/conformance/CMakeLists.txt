# tests for conformance/: the suite over the built-ins, and over a plugin-style registry with a
# deliberately broken estimator that the suite must catch.
bb_add_test(conformance_builtin_test SOURCES builtin_conformance_test.cc DEPS bb::conformance)
bb_add_test(conformance_plugin_test SOURCES plugin_conformance_test.cc DEPS bb::conformance)
