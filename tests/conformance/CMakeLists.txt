# tests for conformance/: the suite over the built-ins, and over a plugin-style registry with a
# deliberately broken estimator that the suite must catch.
bb_add_test(conformance_test
  SOURCES builtin_conformance_test.cc plugin_conformance_test.cc DEPS bb::conformance bb::estimators)
