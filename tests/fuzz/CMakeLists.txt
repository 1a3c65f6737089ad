# tests/fuzz: not built yet
