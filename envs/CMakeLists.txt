bb_add_library(envs
  SOURCES
    src/data_file.cc
    src/model_file.cc
    src/noise.cc
    src/noise_deterministic.cc
    src/noise_random.cc
    src/noise_truncated_gaussian.cc
    src/sampling.cc
    src/scenario.cc
    src/scenario_constant_velocity.cc
    src/scenario_pendulum.cc
    src/scenario_random_stable.cc
    src/scenario_scalar.cc
    src/scenario_van_der_pol.cc
    src/simulate.cc
  DEPS bb::core bb::yaml yaml-cpp fmt::fmt Boost::headers)
