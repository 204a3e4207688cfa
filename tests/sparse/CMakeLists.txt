# The sparse track (sparse/), the sparse-grid scenario (envs/) and the interval steps (core/). One
# executable with the allocation counter linked in: sm-box's steps must not allocate.
bb_add_test(sparse_test
  SOURCES box_noise_test.cc interval_box_test.cc kf_sparse_test.cc sm_box_test.cc
          sparse_grid_test.cc sparse_registry_test.cc sparse_track_test.cc
  DEPS bb::sparse bb::envs bb::estimators bb_test_alloc)
# GCC 12's false -Wrestrict inside std::string at -O3 (GCC bug 105329), as in tests/cli.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(sparse_test PRIVATE -Wno-restrict)
endif()
