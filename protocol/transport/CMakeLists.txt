# protocol/transport: not built yet
