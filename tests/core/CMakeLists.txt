bb_add_test(core_params_test
  SOURCES params_test.cc number_text_test.cc quote_test.cc DEPS bb::core)
bb_add_test(core_sets_test
  SOURCES ellipsoid_test.cc containment_test.cc box_test.cc noise_bound_test.cc psd_factor_test.cc
  DEPS bb::core)
bb_add_test(core_minkowski_test SOURCES minkowski_test.cc DEPS bb::core)
bb_add_test(core_intersection_test SOURCES intersection_test.cc DEPS bb::core)
bb_add_test(core_sets_alloc_test SOURCES sets_alloc_test.cc DEPS bb::core bb_test_alloc)
bb_add_test(core_mvee_test SOURCES mvee_test.cc DEPS bb::core bb_test_alloc)
bb_add_test(core_random_test SOURCES random_test.cc DEPS bb::core bb_test_alloc)
