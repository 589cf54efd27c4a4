# After linking (host build; included by the top CMakeLists.txt once `ins`
# exists): initial BIT's reference checksum, and the BIT test variants.
#
# tools/elfcrc computes the CRC-32 of the non-writable loadable segments of
# the linked file and writes it into the image's bit_crc_record (bit.h).
# ins is a PIE: its text is position independent, so the CRC of the mapped
# text equals the file's.
#
# elfcrc is the step itself, not an instrument: built whenever the host INS
# is, whatever the INS_BUILD_* options say (cmake/ins_groups.cmake), into
# tools/ of the build tree beside the tools. It links the BIT's own CRC
# (bit/bit_crc.c) and nothing else of the INS.
add_executable(elfcrc tools/elfcrc/elfcrc.c tools/elfcrc/elfcrc_elf.c bit/bit_crc.c)
target_compile_definitions(elfcrc PRIVATE ${INS_POSIX_DEFS})
# bit.h and ins_config.h, headers only (the CRC is bit_crc.c alone)
target_include_directories(elfcrc PRIVATE bit/include src/core/include)
target_link_libraries(elfcrc PRIVATE ins_build)
set_target_properties(elfcrc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)

function(ins_stamp_crc target)
  add_dependencies(${target} elfcrc)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND elfcrc -q $<TARGET_FILE:${target}>
    COMMENT "elfcrc: BIT reference checksum of ${target}"
    VERBATIM)
endfunction()

ins_stamp_crc(ins)

# Test variants of ins with a hardware fault for one BIT test
# (bit/inject/bit_inject.c): ins_bitfault_register, _address, _arithmetic.
# Used by tests/e2e/bit_faults.sh and, from the board build's host tools,
# by the board's BIT tests, to compare both targets.
if(INS_TESTS OR INS_BOARD_HOST_HELPERS)
  set(_bit_faults register address arithmetic)
  set(_n 1)
  foreach(_fault ${_bit_faults})
    set(_t ins_bitfault_${_fault})
    add_executable(${_t} drivers/posix/main_posix.c bit/inject/bit_inject.c)
    target_compile_definitions(${_t} PRIVATE ${INS_POSIX_DEFS} BIT_INJECT=${_n})
    set_target_properties(${_t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_link_libraries(${_t} PRIVATE ins_posix_app)
    ins_link_port(${_t} ins_posix)
    ins_stamp_crc(${_t})
    math(EXPR _n "${_n} + 1")
  endforeach()
endif()

# The board build (cmake/board.cmake) builds this tree for the host as an
# external project and needs its host-side test helpers.
if(INS_BOARD_HOST_HELPERS)
  add_subdirectory(tests/board/host)
endif()
