# bb_add_library(verify ...) is being written
