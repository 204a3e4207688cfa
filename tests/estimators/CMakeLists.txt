# tests for estimators/
bb_add_test(estimators_kf_test SOURCES kf_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
