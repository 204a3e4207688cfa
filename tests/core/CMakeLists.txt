bb_add_test(core_params_test SOURCES params_test.cc DEPS bb::core)
