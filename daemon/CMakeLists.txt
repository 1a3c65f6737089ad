# daemon: not built yet
