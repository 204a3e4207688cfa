# The estimator conformance suite (estimator_conformance.h), exported for plugin authors: link
# bb::conformance into a GoogleTest executable and add one BB_INSTANTIATE_ESTIMATOR_CONFORMANCE
# line (docs/plugins.md). Only built with BB_BUILD_TESTS, because it needs GoogleTest.

# The allocation counter replaces malloc and operator new (alloc_counter.h). Its own archive so that
# test executables that only count allocations (tests/support's bb_test_alloc) can link it; its
# replacements are linked into an executable exactly when the executable calls AllocationCount(),
# which the suite's checks do.
bb_add_library(alloc_counter SOURCES src/alloc_counter.cc)

bb_add_library(conformance
  SOURCES
    src/contract_checks.cc
    src/containment_checks.cc
    src/options.cc
    src/runs.cc
    src/suite.cc
  DEPS bb::estimator_api bb::envs bb::verify bb::alloc_counter GTest::gtest Boost::headers fmt::fmt)
