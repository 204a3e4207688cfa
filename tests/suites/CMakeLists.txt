# The schema and the thread pool need no estimator or scenario; they link on their own.
bb_add_test(suites_schema_test SOURCES suite_file_test.cc parallel_for_test.cc DEPS bb::suites)
# The trial loop, validation against the registries, and the runner.
bb_add_test(suites_test SOURCES trial_test.cc validate_test.cc runner_test.cc verdict_test.cc DEPS bb::suites)
target_compile_definitions(suites_test PRIVATE BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Falsification: the decision space, then the search against sound and deliberately unsound
# filters (registered only in the tests' own registry), and the runner's guarantee verdicts.
bb_add_test(suites_falsification_space_test SOURCES falsification_space_test.cc DEPS bb::suites)
bb_add_test(suites_falsification_test
  SOURCES falsification_test.cc unsound_estimators.cc DEPS bb::suites)
bb_add_test(suites_guarantee_test
  SOURCES runner_guarantee_test.cc unsound_estimators.cc DEPS bb::suites)
# Every declared parameter range of the built-in estimators, scenarios and noise generators.
bb_add_test(suites_param_ranges_test SOURCES param_ranges_test.cc DEPS bb::suites)
# The held-out style list: unsound variants the falsifier and Monte Carlo must catch on every
# catalog scenario where they are unsound, and the controls that must pass.
bb_add_test(suites_unsound_variants_test
  SOURCES unsound_variants_test.cc unsound_estimators.cc DEPS bb::suites)
