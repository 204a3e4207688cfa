# Test-only support code. bb_test_alloc gives tests the allocation counter (support/alloc_counter.h,
# implemented by bb::alloc_counter in conformance/): link it only into test executables that check
# the no-allocation contract, since it replaces malloc and operator new.
add_library(bb_test_alloc INTERFACE)
target_include_directories(bb_test_alloc INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bb_test_alloc INTERFACE bb::alloc_counter)
