bb_add_test(core_params_test
  SOURCES params_test.cc number_text_test.cc quote_test.cc DEPS bb::core)
bb_add_test(core_sets_test
  SOURCES ellipsoid_test.cc containment_test.cc box_test.cc noise_bound_test.cc psd_factor_test.cc
  DEPS bb::core)
bb_add_test(core_minkowski_test SOURCES minkowski_test.cc DEPS bb::core)
bb_add_test(core_intersection_test
  SOURCES strip_intersector_test.cc ellipsoidal_intersector_test.cc DEPS bb::core)
bb_add_test(core_sets_alloc_test SOURCES sets_alloc_test.cc DEPS bb::core bb_test_alloc)
bb_add_test(core_mvee_test
  SOURCES mvee_test.cc symmetric_eigen_test.cc DEPS bb::core bb_test_alloc)
bb_add_test(core_random_test SOURCES random_test.cc DEPS bb::core bb_test_alloc)
# GCC 12 reports a false -Warray-bounds inside Eigen's inlined aligned loads of the test's
# reference formulas (it depends on inlining decisions, not on the code; GCC bug 105523 family).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(core_intersection_test PRIVATE -Wno-array-bounds)
endif()
