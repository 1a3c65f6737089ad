# protocol/codec: not built yet
