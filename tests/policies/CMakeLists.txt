# One executable for policies/. It links the allocation counter (the per-step no-allocation
# contract of the policies, and of PPO's networks, loss and optimiser, is checked here) and the
# estimators (the belief moments that the feature maps read are published by kf, ekf, ukf and pf).
bb_add_test(policies_test
  SOURCES
    adam_test.cc
    belief_moments_test.cc
    features_test.cc
    gae_test.cc
    goal_seeking_test.cc
    learned_policy_test.cc
    mlp_test.cc
    policy_file_test.cc
    ppo_alloc_test.cc
    ppo_gradient_test.cc
    registry_test.cc
    running_normalizer_test.cc
    shield_test.cc
  DEPS bb::policies bb::estimators bb_test_alloc)
