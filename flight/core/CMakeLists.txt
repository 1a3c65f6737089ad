# flight/core: not built yet
