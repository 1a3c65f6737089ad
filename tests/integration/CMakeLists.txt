# tests/integration: not built yet
