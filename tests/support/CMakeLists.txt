# allocation counter library: see alloc_counter.h
