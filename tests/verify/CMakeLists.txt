# Statistics, per-step records, the budgeted search, and the ground-truth check of logged data
# against the declared bounds (envs simulates the data).
bb_add_test(verify_test
  SOURCES
    clopper_pearson_test.cc
    falsify_test.cc
    noise_check_test.cc
    quantile_test.cc
    step_record_test.cc
    summarize_test.cc
    timing_histogram_test.cc
  DEPS bb::verify bb::verify_search bb::envs)
