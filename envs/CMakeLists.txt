# bb_add_library(envs ...) is being written
