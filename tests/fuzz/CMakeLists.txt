# tests/fuzz: libFuzzer targets (clang only), built by the `fuzz` preset (build-fuzz) and run bounded by
# scripts/run-fuzzers.sh. The codec itself is compiled with -fsanitize=fuzzer-no-link,address,undefined
# in that tree (protocol/codec/CMakeLists.txt), so coverage reaches into every decoder.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz: libFuzzer needs clang (use the `fuzz` preset); fuzzers not built")
  return()
endif()

set(ADCS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(name fuzz_protocol_decode fuzz_protocol_sdo fuzz_protocol_text)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE adcs_protocol_codec)
  target_compile_options(${name} PRIVATE ${ADCS_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${ADCS_FUZZ_FLAGS})
  adcs_set_warnings(${name})
endforeach()
