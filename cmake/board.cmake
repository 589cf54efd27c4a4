# The board build (INS_TARGET=board; cmake --preset board): the same
# src/ and bit/ (INS_CORE_SOURCES) with drivers/board/ for the QEMU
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

# The board's sizes for 24 KiB of RAM are the overlay of include/ins_config.h,
# drivers/board/ins_config_board.h (the defaults there are the host's); the
# whole build sees them, as ins_config.h is read first by every user.
set(INS_BOARD_DEFS "INS_CONFIG_OVERLAY=\"ins_config_board.h\"")

# The acceptance run of the EC (src/ectest*.c, ins --ec-test) needs over
# 100 KiB of RAM for its evidence and 20 KiB of flash: not in this 32 KiB /
# 128 KiB image. drivers/board/ectest_board.c gives its schedule row a body
# that does nothing (docs/ec-acceptance.md).
set(INS_BOARD_CORE_SOURCES ${INS_CORE_SOURCES})
list(FILTER INS_BOARD_CORE_SOURCES EXCLUDE REGEX ".*/src/ectest[a-z_]*\\.c$")
list(APPEND INS_BOARD_CORE_SOURCES ${CMAKE_SOURCE_DIR}/drivers/board/ectest_board.c)
add_library(ins_core STATIC ${INS_BOARD_CORE_SOURCES})
target_include_directories(ins_core PUBLIC ${CMAKE_SOURCE_DIR}/include
                                           ${CMAKE_SOURCE_DIR}/drivers/board)
target_compile_definitions(ins_core PUBLIC ${INS_BOARD_DEFS})
# each object's frame sizes (.su next to the object), read by
# tests/board/stack_usage.py for the worst-case stack
target_compile_options(ins_core PUBLIC -fstack-usage)
# Flash (128 KiB) is nearly full: the code that runs at an operator's pace
# or once a second is built for size (docs/board.md, "Budgets"): the
# command interpreter, the parameter database, the console (background)
# and the error model's step
# (three slices of a few dozen operations, 1 Hz).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/cmd.c ${CMAKE_SOURCE_DIR}/src/errm.c
                            ${CMAKE_SOURCE_DIR}/src/con.c ${CMAKE_SOURCE_DIR}/src/con_screen.c
                            ${CMAKE_SOURCE_DIR}/src/param.c
                            PROPERTIES COMPILE_OPTIONS -Os)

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
file(GLOB INS_BOARD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/drivers/board/*.c)
set(INS_BOARD_LD ${CMAKE_SOURCE_DIR}/linker/mps2_an385.ld)
find_program(INS_ARM_SIZE NAMES arm-none-eabi-size REQUIRED)

# An image of the board: drivers/board/ and ins_core with the linker script.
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
  target_link_libraries(${name} PRIVATE ins_core m)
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
