# The one place where the project's warning set lives (ARCHITECTURE.md "Build").
# Call adcs_set_warnings(<target>) on every first-party target.
set(ADCS_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
  -Wnon-virtual-dtor -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  -Wformat=2 -Wimplicit-fallthrough -Wcast-align -Wunused)

function(adcs_set_warnings target)
  target_compile_options(${target} PRIVATE ${ADCS_WARNING_FLAGS})
  if(ADCS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Convenience: a first-party executable that lands in bin/ with warnings applied.
function(adcs_executable name)
  add_executable(${name} ${ARGN})
  adcs_set_warnings(${name})
endfunction()
