# One executable for estimators/, one more for the tests that count allocations (bb_test_alloc
# replaces malloc and operator new, so it is linked only where the no-allocation contract is
# checked).
bb_add_test(estimators_test
  SOURCES
    ekf_test.cc
    guaranteed_inconsistency_test.cc
    registry_test.cc
    sbm_gain_test.cc
    sdp_problem_test.cc
    sm_ellipsoid_containment_test.cc
    sm_ellipsoid_nonlinear_test.cc
    sm_sdp_containment_test.cc
    sm_sdp_test.cc
    step_loop_test.cc
    ukf_test.cc
  DEPS bb::estimators bb::envs)
# The SDP layer is private to bb_estimators: its header is reached through the source folder.
target_include_directories(estimators_test PRIVATE ${PROJECT_SOURCE_DIR}/estimators/src)
bb_add_test(estimators_alloc_test
  SOURCES
    ekf_ukf_fixed_size_test.cc
    gaussian_filters_test.cc
    kf_fixed_size_test.cc
    kf_test.cc
    linearization_test.cc
    pf_test.cc
    sbm_fixed_size_test.cc
    sbm_test.cc
    sbm_update_test.cc
    sm_ellipsoid_fixed_size_test.cc
    sm_ellipsoid_test.cc
  DEPS bb::estimators bb::envs bb_test_alloc)
