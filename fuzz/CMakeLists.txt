# libFuzzer targets (clang only; cmake --preset fuzz). Not in the default
# build. The whole build carries the fuzzer's coverage instrumentation and
# ASan + UBSan (ins_build); the targets link the firmware and the test port.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "INS_FUZZ needs clang (libFuzzer): configure with CC=clang or --preset fuzz")
endif()

foreach(name fuzz_cmd fuzz_param fuzz_proto fuzz_ctl)
  add_executable(${name} ${name}.c)
  target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  ins_link_port(${name} ins_testport)
endforeach()
# fuzz_proto observes the decoder -> protocol and protocol -> word driver
# hand-overs (the real functions are called, nothing is replaced).
target_link_options(fuzz_proto PRIVATE -Wl,--wrap=proto_on_word -Wl,--wrap=pio_tx_word)
# the two findings of fuzz_proto are fixed (fuzz/NOTES.md): their checks on
target_compile_definitions(fuzz_proto PRIVATE FUZZ_PROTO_TX_LIVENESS FUZZ_PROTO_NEWEST_IN_FRAME)
