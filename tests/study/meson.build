# tests/study
