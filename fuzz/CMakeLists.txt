# libFuzzer targets (clang only; cmake --preset fuzz). Not in the default
# build. The core is compiled again here with the fuzzer's coverage
# instrumentation and ASan + UBSan, with the test port (no devices).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "INS_FUZZ needs clang (libFuzzer): configure with CC=clang or --preset fuzz")
endif()

set(INS_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                   -fno-omit-frame-pointer -g)
file(GLOB INS_FUZZ_PORT CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/drivers/test/*.c)
add_library(ins_fuzzcore STATIC ${INS_CORE_SOURCES} ${INS_FUZZ_PORT})
target_include_directories(ins_fuzzcore PUBLIC ${CMAKE_SOURCE_DIR}/include
                           ${CMAKE_SOURCE_DIR}/drivers/test)
target_compile_definitions(ins_fuzzcore PRIVATE ${INS_POSIX_DEFS})
target_compile_options(ins_fuzzcore PRIVATE ${INS_FUZZ_FLAGS})
target_link_libraries(ins_fuzzcore PUBLIC m)

foreach(name fuzz_cmd fuzz_param fuzz_proto fuzz_ctl)
  add_executable(${name} ${name}.c)
  target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
  target_compile_options(${name} PRIVATE ${INS_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ins_fuzzcore m)
endforeach()
# fuzz_proto observes the decoder -> protocol and protocol -> word driver
# hand-overs (the real functions are called, nothing is replaced).
target_link_options(fuzz_proto PRIVATE -Wl,--wrap=proto_on_word -Wl,--wrap=pio_tx_word)
target_include_directories(fuzz_proto PRIVATE ${CMAKE_SOURCE_DIR}/drivers/test)
# the two findings of fuzz_proto are fixed (fuzz/NOTES.md): their checks on
target_compile_definitions(fuzz_proto PRIVATE FUZZ_PROTO_TX_LIVENESS FUZZ_PROTO_NEWEST_IN_FRAME)
