# flight/app: not built yet
