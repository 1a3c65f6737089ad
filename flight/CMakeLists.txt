add_subdirectory(core)  # target adcs_flight_core (pure library)
add_subdirectory(app)   # adcs-fsw
