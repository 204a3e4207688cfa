# The strict YAML reader shared by the model-file (envs), suite-file (suites) and gain-file
# (estimators) readers: core plus yaml-cpp, so every library that reads YAML may depend on it
# without seeing a sibling.
bb_add_library(yaml
  SOURCES
    src/strict_yaml.cc
  DEPS bb::core yaml-cpp fmt::fmt)
