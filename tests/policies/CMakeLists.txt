# One executable for policies/. It links the allocation counter (the per-step no-allocation
# contract of the policies is checked here) and the estimators (the belief moments that the
# feature maps read are published by kf, ekf, ukf and pf).
bb_add_test(policies_test
  SOURCES
    belief_moments_test.cc
    features_test.cc
    goal_seeking_test.cc
    ppo_gradient_test.cc
    registry_test.cc
    shield_test.cc
  DEPS bb::policies bb::estimators bb_test_alloc)
