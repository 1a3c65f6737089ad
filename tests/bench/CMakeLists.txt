# tests/bench: not built yet
