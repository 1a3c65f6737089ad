# bench: not built yet
