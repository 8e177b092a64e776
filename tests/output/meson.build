# tests/output
