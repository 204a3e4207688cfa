# tests for envs/
