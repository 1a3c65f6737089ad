# protocol/faults: not built yet
