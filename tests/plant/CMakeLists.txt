# tests/plant: not built yet
