# tests for verify/
