# Test-only support code. bb_test_alloc replaces operator new to count allocations; link it only
# into test executables that check the no-allocation contract.
add_library(bb_test_alloc STATIC alloc_counter.cc)
target_include_directories(bb_test_alloc PUBLIC ${PROJECT_SOURCE_DIR}/tests)
