# tests/faults: not built yet
