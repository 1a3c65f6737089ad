# adcs_process_bus: the bus adapter the two processes (adcs-plantd, adcs-fsw) share — open by URI with the
# fault decorator, string errors, transport announcements routed to spdlog. Header-only; it is the one
# piece of protocol/ that may log (docs/architecture.md), because it runs only inside the processes.
add_library(adcs_process_bus INTERFACE)
target_include_directories(adcs_process_bus INTERFACE include)
target_link_libraries(adcs_process_bus INTERFACE adcs_protocol_transport adcs_protocol_faults spdlog::spdlog tl::expected)
