# tests/transport: not built yet
