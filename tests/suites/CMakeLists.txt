# tests for suites/
