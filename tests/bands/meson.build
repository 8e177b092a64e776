# tests/bands
