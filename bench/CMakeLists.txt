# bb_bench is being written
