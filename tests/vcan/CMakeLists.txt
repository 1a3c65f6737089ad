# tests/vcan: not built yet
