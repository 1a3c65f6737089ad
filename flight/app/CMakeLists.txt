# flight/app: the adcs-fsw process (SYNC-driven executive, watchdogs, bus I/O). No algorithms here.

add_library(adcs_fsw_executive STATIC
  src/cycle_collector.cpp)
target_include_directories(adcs_fsw_executive PUBLIC include)
adcs_set_warnings(adcs_fsw_executive)
