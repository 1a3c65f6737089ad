# protocol/: the ICD codec (standard library only) and, in a separate target, the bus transports.
add_subdirectory(codec)      # target adcs_protocol_codec
add_subdirectory(transport)  # target adcs_protocol_transport
add_subdirectory(faults)     # target adcs_protocol_faults: fault-injecting bus decorator
add_subdirectory(process_bus) # target adcs_process_bus: the processes' shared bus adapter (spdlog)
add_subdirectory(tools)      # ICD tools (schedule bus load, frame encode/decode)
