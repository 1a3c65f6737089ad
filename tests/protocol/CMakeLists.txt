# tests/protocol: not built yet
