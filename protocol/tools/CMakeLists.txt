# protocol/tools: not built yet
