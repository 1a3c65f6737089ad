# The installed, relocated tree runs (issue 16). Needs the programs built (the `all` target).
if(TARGET adcs-bench AND TARGET adcs-plantd AND TARGET adcs-fsw)
  add_test(NAME install_relocatable
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_relocatable.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_relocatable PROPERTIES LABELS "install;integration" TIMEOUT 300)
endif()
