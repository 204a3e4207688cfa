# One executable for core/, one more for the tests that count allocations (bb_test_alloc replaces
# malloc and operator new, so it is linked only where the no-allocation contract is checked).
bb_add_test(core_test
  SOURCES
    box_test.cc
    containment_test.cc
    ellipsoid_test.cc
    ellipsoidal_intersector_test.cc
    minkowski_test.cc
    noise_bound_test.cc
    number_text_test.cc
    params_test.cc
    polynomial_roots_test.cc
    psd_factor_test.cc
    instruction_set_test.cc
    quote_test.cc
    strip_intersector_test.cc
  DEPS bb::core)
# The root finder is internal to bb_core: its header is reached through the source folder.
target_include_directories(core_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
bb_add_test(core_alloc_test
  SOURCES containment_alloc_test.cc mvee_test.cc random_test.cc sets_alloc_test.cc
    symmetric_eigen_test.cc
  DEPS bb::core bb_test_alloc)
# GCC 12 reports a false -Warray-bounds inside Eigen's inlined aligned loads of the intersection
# tests' reference formulas (it depends on inlining decisions, not on the code; GCC bug 105523
# family).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(strip_intersector_test.cc ellipsoidal_intersector_test.cc
    PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()
