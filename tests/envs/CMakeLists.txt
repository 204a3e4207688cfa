bb_add_test(envs_test
  SOURCES
    data_file_test.cc
    model_file_test.cc
    noise_test.cc
    nonlinear_maps_test.cc
    nonlinear_scenario_test.cc
    scenario_test.cc
    simulate_test.cc
    task_mountain_hike_test.cc
    task_safe_nav_test.cc
    task_test.cc
  DEPS bb::envs)
# The no-allocation contract of task episodes (bb_test_alloc replaces malloc and operator new, so
# it gets an executable of its own).
bb_add_test(envs_alloc_test
  SOURCES task_alloc_test.cc
  DEPS bb::envs bb_test_alloc)
