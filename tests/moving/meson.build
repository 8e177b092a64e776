# tests/moving
