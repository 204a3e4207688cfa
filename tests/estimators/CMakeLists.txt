# tests for estimators/
bb_add_test(estimators_kf_test SOURCES kf_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
bb_add_test(estimators_registry_test SOURCES registry_test.cc DEPS bb::estimators)
bb_add_test(estimators_contract_test SOURCES contract_test.cc DEPS bb::estimators bb_test_alloc)
bb_add_test(estimators_sm_ellipsoid_containment_test
  SOURCES sm_ellipsoid_containment_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_sm_ellipsoid_test
  SOURCES sm_ellipsoid_test.cc DEPS bb::estimators bb_test_alloc)
