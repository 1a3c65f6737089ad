# protocol/tools: adcs-icd (bus load, encode, decode). Links only the codec (and CLI11 for the CLI).
adcs_executable(adcs-icd main.cpp examples.cpp signals_json.cpp)
target_link_libraries(adcs-icd PRIVATE adcs_protocol_codec CLI11::CLI11)
