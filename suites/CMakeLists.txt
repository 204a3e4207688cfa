# bb_add_library(suites ...) is being written
