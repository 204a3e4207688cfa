# tests for estimators/
