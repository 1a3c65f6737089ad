# paths/: where the programs find their data tree (issue 16): $ADCS_HIL_DATA_DIR, else
# <executable dir>/../share/adcs-hil. Standard library only; any module may link it.
add_library(adcs_data_paths STATIC src/data_dir.cpp)
target_include_directories(adcs_data_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
adcs_set_warnings(adcs_data_paths)
