# bench/tools: not built yet
