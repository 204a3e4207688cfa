# the beliefbench executable is being written
