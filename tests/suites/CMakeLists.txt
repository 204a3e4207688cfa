# The suite schema, the thread pool, the trial loop, validation, the runner and its verdicts; the
# falsification space and search against sound and deliberately unsound filters (registered only in
# the tests' own registry, unsound_estimators.cc); every declared parameter range of the built-ins;
# and the held-out style list of unsound variants that the falsifier and Monte Carlo must catch.
# And the closed-loop episode runner, PPO training, and trained policies in closed-loop suites.
bb_add_test(suites_test
  SOURCES
    belief_env_test.cc
    closed_loop_episodes_test.cc
    closed_loop_setup_test.cc
    closed_loop_suite_test.cc
    closed_loop_test.cc
    falsification_space_test.cc
    falsification_test.cc
    file_policy_suite_test.cc
    parallel_for_test.cc
    param_ranges_test.cc
    ppo_trainer_test.cc
    runner_guarantee_test.cc
    runner_test.cc
    suite_file_test.cc
    trial_test.cc
    unsound_estimators.cc
    unsound_variants_test.cc
    validate_test.cc
    verdict_test.cc
    work_group_test.cc
  DEPS bb::suites)
# work_group_test.cc reaches the runner's block pieces (block_runner.h, outcome_archive.h).
target_include_directories(suites_test PRIVATE ${PROJECT_SOURCE_DIR}/suites/src)
target_compile_definitions(suites_test PRIVATE BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The no-allocation contracts of the closed-loop episode and of the trial loop's steps with their
# records (bb_test_alloc replaces malloc and operator new, so they get an executable of their own).
bb_add_test(suites_alloc_test
  SOURCES closed_loop_alloc_test.cc trial_alloc_test.cc
  DEPS bb::suites bb_test_alloc)
