# tests for reports/
