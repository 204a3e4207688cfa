bb_add_library(policies
  SOURCES
    src/action_shaping.cc
    src/ellipse_disk.cc
    src/features.cc
    src/goal_seeking.cc
    src/goal_seeking_policy.cc
    src/policy.cc
    src/random_policy.cc
    src/registry.cc
    src/shield.cc
  DEPS bb::core)
