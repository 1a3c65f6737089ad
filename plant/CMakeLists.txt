# plant: not built yet
