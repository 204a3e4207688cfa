bb_add_library(estimators
  SOURCES
    src/estimator.cc
    src/registry.cc
    src/gaussian/kf.cc
    src/set_membership/sm_ellipsoid.cc
  DEPS bb::core)
