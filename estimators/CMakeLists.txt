# The interface, the registry and the plugin entry point (api/), which plugins link on their own.
add_subdirectory(api)

# The built-in families and the registry that holds them (builtin_registry.cc).
bb_add_library(estimators
  SOURCES
    src/builtin_registry.cc
    src/gaussian/ekf.cc
    src/gaussian/gaussian_common.cc
    src/gaussian/kf.cc
    src/gaussian/ukf.cc
    src/particle/particle_kernel.cc
    src/particle/pf.cc
    src/particle/systematic_resampling.cc
    src/set_membership/sbm.cc
    src/set_membership/sbm_estimator.cc
    src/set_membership/sbm_fit.cc
    src/set_membership/sbm_gain_file.cc
    src/set_membership/observation_consistency.cc
    src/set_membership/observation_linearizer.cc
    src/set_membership/sbm_update.cc
    src/set_membership/joint_ellipsoid_sdp.cc
    src/set_membership/sdp_problem.cc
    src/set_membership/set_predictor.cc
    src/set_membership/sm_box.cc
    src/set_membership/sm_ellipsoid.cc
    src/set_membership/sm_sdp.cc
  DEPS bb::estimator_api bb::core bb::yaml NLopt::nlopt yaml-cpp SDPA::sdpa)

# The performance gate's injected slowdown (scripts/perf-check shows it has teeth with it): a busy
# wait of this many nanoseconds in every sm-ellipsoid step. 0, the default, compiles to nothing.
set(BB_INJECT_STEP_DELAY_NS 0 CACHE STRING "busy wait (ns) added to every sm-ellipsoid step, for testing the performance gate")
if(NOT BB_INJECT_STEP_DELAY_NS MATCHES "^[0-9]+$")
  message(FATAL_ERROR "BB_INJECT_STEP_DELAY_NS must be a whole number of nanoseconds, got '${BB_INJECT_STEP_DELAY_NS}'")
endif()
set_source_files_properties(src/set_membership/sm_ellipsoid.cc PROPERTIES
  COMPILE_DEFINITIONS "BB_INJECT_STEP_DELAY_NS=${BB_INJECT_STEP_DELAY_NS}")
