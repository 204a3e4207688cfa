bb_add_test(verify_statistics_test
  SOURCES clopper_pearson_test.cc quantile_test.cc summarize_test.cc timing_histogram_test.cc
  DEPS bb::verify)
bb_add_test(verify_step_record_test SOURCES step_record_test.cc DEPS bb::verify)
bb_add_test(verify_falsify_test SOURCES falsify_test.cc DEPS bb::verify)
# The ground-truth check of logged data against the declared bounds (envs simulates the data).
bb_add_test(verify_noise_check_test SOURCES noise_check_test.cc DEPS bb::verify bb::envs)
