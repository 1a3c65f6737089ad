# tests/flight: not built yet
