# Suites: the suite-file schema, its expansion into cells, the trial loop that drives an Estimator
# over a Trajectory, the threaded runner and the conversion of a run into a Report. The one library
# that sees every other one. Also the falsification problem (decision space, objective, search) and
# the data-file writer for its counterexamples. And the closed-loop episode: a policy acting on a
# task from an estimator's belief (or the raw observation), checked step by step.
bb_add_library(suites
  SOURCES
    src/closed_loop.cc
    src/closed_loop_episodes.cc
    src/closed_loop_runner.cc
    src/closed_loop_setup.cc
    src/closed_loop_stats.cc
    src/data_file_text.cc
    src/falsification.cc
    src/falsification_space.cc
    src/memory_estimate.cc
    src/parallel_for.cc
    src/read_suite_file.cc
    src/runner.cc
    src/suite_file.cc
    src/suite_report.cc
    src/suite_trial.cc
    src/trial.cc
    src/validate.cc
    src/version.cc
  DEPS bb::core bb::yaml bb::estimators bb::envs bb::verify bb::policies bb::reports yaml-cpp
       Threads::Threads)
target_compile_definitions(bb_suites PRIVATE BB_VERSION="${PROJECT_VERSION}")
