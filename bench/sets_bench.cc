// written by the set-geometry engineer
