# bb_add_library(reports ...) is being written
