# The process soak (scripts/soak_processes.py, `scripts/soak.sh --processes`): the shortened CI form of
# issue 8's 24 h lock-step soak of the two real processes. 0.2 simulated hours (7200 cycles) twice over
# the UDP fallback: RSS of adcs-plantd and adcs-fsw flat after the warm-up, counters sane, the rerun
# bit-identical (bus.log payload digest, truth.csv digest). ~10 s. The full 24 h run: docs/reliability.md.
add_test(NAME test_soak_processes_short
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/soak_processes.py --short
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/soak-processes-short)
set_tests_properties(test_soak_processes_short PROPERTIES LABELS integration TIMEOUT 120)
