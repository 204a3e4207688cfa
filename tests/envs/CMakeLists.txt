bb_add_test(envs_test
  SOURCES
    data_file_test.cc
    model_file_test.cc
    noise_test.cc
    nonlinear_maps_test.cc
    nonlinear_scenario_test.cc
    scenario_test.cc
    simulate_test.cc
  DEPS bb::envs)
