# adcs-model: a command-line probe of the astro models (one JSON object per line on stdout).
adcs_executable(adcs-model adcs_model_main.cpp model_commands.cpp)
target_link_libraries(adcs-model PRIVATE adcs_astro CLI11::CLI11)
