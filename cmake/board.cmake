# The board build (INS_TARGET=board; cmake --preset board): the same
# src/ and bit/ libraries (src/CMakeLists.txt) with drivers/board/ for the QEMU
# mps2-an385, linked with linker/mps2_an385.ld, stamped with initial BIT's
# reference checksum and sized. Included by the top CMakeLists.txt.
#
# Targets:
#   ins                 ins.elf, the firmware
#   ins_bit_<test>      ins_bit_{register,address,arithmetic}.elf, test-only
#                       images with a fault for one BIT test
#                       (bit/inject/bit_inject.c)
#   ins_host            this source tree built for the host
#                       (build/board/host): elfcrc for the post-link step,
#                       and the host ins, ins_bitfault_* and tools (ecsim)
#                       the board tests run against the image; the
#                       INS_BUILD_* options pass through to it
#   board_perf          not a test: runs the image under QEMU and prints the
#                       footprint and frame timing (docs/performance.md)
# Tests (label board, tests/board/): ctest --preset board.

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" OR NOT CMAKE_C_COMPILER MATCHES "arm-none-eabi")
  message(FATAL_ERROR "INS_TARGET=board needs the cross toolchain: "
                      "cmake --preset board (cmake/arm-none-eabi.cmake)")
endif()

# The firmware's libraries are the host's (src/CMakeLists.txt): the board's
# sizes for 24 KiB of RAM are the overlay of ins_config.h
# (drivers/board/ins_config_board.h, INS_BOARD_DEFS in the top
# CMakeLists.txt), each object is built with -fstack-usage for
# tests/board/stack_usage.py, and ins_ectest is drivers/board/ectest_board.c
# (the acceptance run does not fit this image; docs/ec-acceptance.md).

# ---- the host side: elfcrc (post-link), and what the tests compare with ----
include(ExternalProject)
set(INS_HOST_DIR ${CMAKE_BINARY_DIR}/host)
set(INS_ELFCRC ${INS_HOST_DIR}/tools/elfcrc)
ExternalProject_Add(ins_host
  SOURCE_DIR ${CMAKE_SOURCE_DIR}
  BINARY_DIR ${INS_HOST_DIR}
  CMAKE_ARGS -DINS_TARGET=host -DINS_TESTS=OFF -DINS_BOARD_HOST_HELPERS=ON
             -DCMAKE_BUILD_TYPE=Release
             # the board build's choice of instruments (cmake/ins_groups.cmake)
             -DINS_BUILD_TOOLS=${INS_BUILD_TOOLS} -DINS_BUILD_ORACLES=${INS_BUILD_ORACLES}
             -DINS_BUILD_BENCH=${INS_BUILD_BENCH}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${INS_ELFCRC})

# ---- the images ----
# drivers/board/: the board's port and platform, compiled into each image
# (the composition root); a NEW board file goes in this list.
# ectest_board.c is ins_ectest's board body (src/CMakeLists.txt).
set(INS_BOARD_SOURCES)
foreach(_f main_board startup_board syscalls_board semihost_board crit_board timer_board
           link_board console_board dx_board opts_board report_board ddiv_board)
  list(APPEND INS_BOARD_SOURCES ${CMAKE_SOURCE_DIR}/drivers/board/${_f}.c)
endforeach()
set(INS_BOARD_LD ${CMAKE_SOURCE_DIR}/linker/mps2_an385.ld)
find_program(INS_ARM_SIZE NAMES arm-none-eabi-size REQUIRED)

# An image of the board: drivers/board/ and the firmware with the linker script.
# Double division by drivers/board/ddiv_board.c (a third of libgcc's
# instructions, the same bits): the linker sends every call of
# __aeabi_ddiv, the firmware's and the libraries', there.
function(ins_board_link name)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${INS_BOARD_LD})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/drivers/board)
  target_link_options(${name} PRIVATE
    -T${INS_BOARD_LD}
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map
    -Wl,--print-memory-usage
    -Wl,--wrap=__aeabi_ddiv
    -u _printf_float)            # the console prints doubles (newlib-nano)
  target_link_libraries(${name} PRIVATE ins_build ins_firmware m)
  target_compile_options(${name} PRIVATE -fstack-usage)
endfunction()

function(ins_board_image name)
  add_executable(${name} ${INS_BOARD_SOURCES} ${ARGN})
  ins_board_link(${name})
  add_dependencies(${name} ins_host)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${INS_ELFCRC} $<TARGET_FILE:${name}>
    COMMAND ${INS_ARM_SIZE} $<TARGET_FILE:${name}>
    VERBATIM)
endfunction()

ins_board_image(ins)

# Test-only: the division of ddiv_board.c against libgcc's, on the board
# (tests/board/ddiv.sh); its own main instead of main_board.c's.
set(INS_BOARD_TEST_SOURCES ${INS_BOARD_SOURCES})
list(FILTER INS_BOARD_TEST_SOURCES EXCLUDE REGEX ".*/main_board\\.c$")
add_executable(ins_ddiv_test ${INS_BOARD_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/tests/board/ddiv_test.c)
ins_board_link(ins_ddiv_test)

set(_n 1)
foreach(_fault register address arithmetic)
  ins_board_image(ins_bit_${_fault} ${CMAKE_SOURCE_DIR}/bit/inject/bit_inject.c)
  target_compile_definitions(ins_bit_${_fault} PRIVATE BIT_INJECT=${_n})
  math(EXPR _n "${_n} + 1")
endforeach()

# ---- QEMU ----
find_program(INS_QEMU NAMES qemu-system-arm)
if(NOT INS_QEMU)
  message(WARNING "qemu-system-arm not found: the board tests will fail "
                  "(apt-get install qemu-system-arm)")
  set(INS_QEMU qemu-system-arm)
endif()

# What the board scripts get (tests/board/*.sh).
set(INS_BOARD_ENV
    QEMU=${INS_QEMU}
    INS_ELF=$<TARGET_FILE:ins>
    INS_DDIV_TEST_ELF=$<TARGET_FILE:ins_ddiv_test>
    INS_BOARD_DIR=${CMAKE_BINARY_DIR}
    INS_HOST_DIR=${INS_HOST_DIR}
    INS_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    INS_ARM_SIZE=${INS_ARM_SIZE})

add_custom_target(board_perf
  COMMAND ${CMAKE_COMMAND} -E env ${INS_BOARD_ENV}
          bash ${CMAKE_SOURCE_DIR}/tests/board/board_perf.sh
  DEPENDS ins ins_host
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  USES_TERMINAL
  VERBATIM)

if(INS_TESTS)
  enable_testing()
  add_subdirectory(tests/board)
endif()
