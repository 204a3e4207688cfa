# tests for estimators/
bb_add_test(estimators_kf_test SOURCES kf_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
bb_add_test(estimators_registry_test SOURCES registry_test.cc DEPS bb::estimators)
bb_add_test(estimators_sm_ellipsoid_containment_test
  SOURCES sm_ellipsoid_containment_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_sm_ellipsoid_test
  SOURCES sm_ellipsoid_test.cc DEPS bb::estimators bb_test_alloc)
bb_add_test(estimators_sm_sdp_test SOURCES sm_sdp_test.cc DEPS bb::estimators)
bb_add_test(estimators_sm_sdp_containment_test
  SOURCES sm_sdp_containment_test.cc DEPS bb::estimators bb::envs)
# The SDP layer is private to bb_estimators: its header is reached through the source folder.
bb_add_test(estimators_sdp_problem_test SOURCES sdp_problem_test.cc DEPS bb::estimators)
target_include_directories(estimators_sdp_problem_test PRIVATE ${PROJECT_SOURCE_DIR}/estimators/src)
bb_add_test(estimators_linearization_test
  SOURCES linearization_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
bb_add_test(estimators_sm_ellipsoid_nonlinear_test
  SOURCES sm_ellipsoid_nonlinear_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_gaussian_filters_test
  SOURCES gaussian_filters_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
bb_add_test(estimators_ekf_test SOURCES ekf_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_ukf_test SOURCES ukf_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_sbm_update_test SOURCES sbm_update_test.cc DEPS bb::estimators bb_test_alloc)
bb_add_test(estimators_sbm_test SOURCES sbm_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
bb_add_test(estimators_sbm_gain_test SOURCES sbm_gain_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_pf_test SOURCES pf_test.cc DEPS bb::estimators bb::envs bb_test_alloc)
# Every guaranteed estimator flags observations its predicted set and the bound rule out.
bb_add_test(estimators_guaranteed_inconsistency_test
  SOURCES guaranteed_inconsistency_test.cc DEPS bb::estimators bb::envs)
bb_add_test(estimators_step_loop_test SOURCES step_loop_test.cc DEPS bb::estimators)
