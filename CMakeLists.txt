# INS simulator: one source tree, three port sets (posix, test, board) chosen here.
cmake_minimum_required(VERSION 3.25)
project(ins_sim VERSION 0.1 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(INS_TESTS "Build the ctest suite" ON)
option(INS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INS_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(INS_TSAN "Build with ThreadSanitizer" OFF)
option(INS_COVERAGE "Instrument src/ and bit/ for gcov (coverage preset)" OFF)
set(INS_TARGET "host" CACHE STRING "host or board")
# ---- which instruments are built (cmake/ins_groups.cmake); the INS, its BIT
# variants and elfcrc (the post-link step) always are
option(INS_BUILD_TOOLS "Build tools/ecsim, insmon, ins-demo, soak" ON)
option(INS_BUILD_ORACLES "Build tools/tracecheck" ON)
option(INS_BUILD_BENCH "Build bench/" ON)
include(cmake/ins_groups.cmake)

# ---- compile options: INTERFACE targets, linked PRIVATE by every target of
# the project (firmware, ports, tools, tests, fuzz, bench): no global
# add_compile_options. ins_warnings is the warnings; ins_build is those and
# the build mode (sanitizers, coverage's -O0, the fuzzer's instrumentation).
# A new target links ins_build (ins_warnings alone only where the mode must
# stay out: the fault shim preloaded into the INS).
add_library(ins_warnings INTERFACE)
target_compile_options(ins_warnings INTERFACE -Wall -Wextra -Werror -Wshadow
                       -Wstrict-prototypes -Wmissing-prototypes -Wno-unused-parameter)
add_library(ins_build INTERFACE)
target_link_libraries(ins_build INTERFACE ins_warnings)
if(INS_SANITIZE)
  target_compile_options(ins_build INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(ins_build INTERFACE -fsanitize=address,undefined)
endif()
if(INS_TSAN)
  if(INS_SANITIZE)
    message(FATAL_ERROR "INS_TSAN and INS_SANITIZE cannot be combined")
  endif()
  target_compile_options(ins_build INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(ins_build INTERFACE -fsanitize=thread)
endif()

if(INS_FUZZ)
  # libFuzzer (fuzz/, clang only): the whole build is instrumented for the
  # fuzzer's coverage with ASan + UBSan; fuzz/ links -fsanitize=fuzzer
  target_compile_options(ins_build INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(ins_build INTERFACE -fsanitize=address,undefined)
endif()

# ---- coverage (preset coverage, tools/coverage-report.sh) -------------------
# Only the firmware (the libraries of src/ and bit/) is instrumented; every
# program links libgcov. -O0 keeps one branch per source condition.
if(INS_COVERAGE)
  target_compile_options(ins_build INTERFACE -O0)
  target_link_options(ins_build INTERFACE --coverage
                      -Wl,-T,${CMAKE_SOURCE_DIR}/cmake/coverage_march.ld)
endif()
function(ins_coverage_instrument target)
  if(INS_COVERAGE)
    target_compile_options(${target} PRIVATE --coverage)
  endif()
endfunction()
# ---- end coverage -----------------------------------------------------------

if(INS_TARGET STREQUAL "board")
  # the board's sizes for 24 KiB of RAM: drivers/board/ins_config_board.h,
  # the overlay of ins_config.h (read first by every user of it)
  set(INS_BOARD_DEFS
      "INS_CONFIG_OVERLAY=\"${CMAKE_SOURCE_DIR}/drivers/board/ins_config_board.h\"")
endif()

# ---- the firmware's libraries (src/CMakeLists.txt, bit/CMakeLists.txt) ----
add_subdirectory(src)
add_subdirectory(bit)

if(INS_TARGET STREQUAL "board")
  include(cmake/board.cmake)
  return()
endif()

# ---- host build -----------------------------------------------------------
# POSIX feature set for the drivers and tools (src/ stays plain C11).
set(INS_POSIX_DEFS _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE _GNU_SOURCE)

# A program of the INS links the whole firmware and one port. The port's
# objects go into the program itself (an OBJECT library): the firmware
# calls the port (port_*.h) and the port calls the link layer back
# (pio_rx_isr, declared in port_link.h), and objects linked ahead of the
# archives need no rescanned link group.
function(ins_link_port target port)
  target_link_libraries(${target} PRIVATE ins_build ins_firmware ${port} m)
endfunction()

# ins_posix_base: the host port's pieces without threads, signals or curses,
# which the tools share with the INS: the clocks (port_clock.h), a pty
# pair, the pcapng capture file.
set(INS_POSIX_BASE_SOURCES drivers/posix/clock_posix.c drivers/posix/pty_posix.c
                           drivers/posix/pcap_posix.c)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND INS_POSIX_BASE_SOURCES drivers/posix/cycles_x86_64.c)
else()
  list(APPEND INS_POSIX_BASE_SOURCES drivers/posix/cycles_generic.c)
endif()
add_library(ins_posix_base STATIC ${INS_POSIX_BASE_SOURCES})
target_compile_definitions(ins_posix_base PRIVATE ${INS_POSIX_DEFS})
target_include_directories(ins_posix_base PUBLIC drivers/posix)
target_link_libraries(ins_posix_base PUBLIC ins_port_api ins_iface PRIVATE ins_build)

# ins_posix: the rest of the host port (port_*.h: timer and frame thread,
# mask, link, console back ends). It sees include/port/ and the port's own
# headers only. A NEW host port file goes in this list.
add_library(ins_posix OBJECT
  drivers/posix/crit_posix.c drivers/posix/timer_posix.c drivers/posix/link_posix.c
  drivers/posix/con_curses.c drivers/posix/con_headless.c)
target_compile_definitions(ins_posix PRIVATE ${INS_POSIX_DEFS})
target_include_directories(ins_posix PUBLIC drivers/posix)
target_link_libraries(ins_posix PUBLIC ins_posix_base ins_port_api pthread rt PRIVATE ins_build)
find_package(Curses)
if(CURSES_FOUND)
  target_include_directories(ins_posix PRIVATE ${CURSES_INCLUDE_DIRS})
  target_link_libraries(ins_posix PUBLIC ${CURSES_LIBRARIES})
  target_compile_definitions(ins_posix PRIVATE INS_HAVE_CURSES=1)
endif()

# --version of ins, ecsim, insmon: git describe at every build
# (cmake/version.cmake), into generated/ins_version.h
set(INS_VERSION_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(ins_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${INS_VERSION_DIR}/ins_version.h
          -DFALLBACK=${PROJECT_VERSION}-nogit -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${INS_VERSION_DIR}/ins_version.h
  COMMENT "version: git describe")

# ins_posix_app: the host program's platform code above the firmware (options,
# outputs, the acceptance run's driver, DX files, the stop): it sees the
# whole firmware and the host port. A NEW host-only file above the
# firmware goes in this list.
add_library(ins_posix_app STATIC
  drivers/posix/opts_posix.c drivers/posix/out_posix.c drivers/posix/ectest_posix.c
  drivers/posix/dx_file_posix.c drivers/posix/stop_posix.c drivers/posix/ctl_posix.c)
add_dependencies(ins_posix_app ins_version)
target_include_directories(ins_posix_app PRIVATE ${INS_VERSION_DIR})
target_compile_definitions(ins_posix_app PRIVATE ${INS_POSIX_DEFS})
target_include_directories(ins_posix_app PUBLIC drivers/posix)
target_link_libraries(ins_posix_app PUBLIC ins_firmware ins_posix_base PRIVATE ins_build)

add_executable(ins drivers/posix/main_posix.c)
target_compile_definitions(ins PRIVATE ${INS_POSIX_DEFS})
# PIE keeps the mapped text identical to the file, so the BIT CRC matches.
set_target_properties(ins PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ins PRIVATE ins_posix_app)
ins_link_port(ins ins_posix)
include(cmake/ins_postlink.cmake OPTIONAL)

# the test port (port_*.h without devices; the unit, conformance and fuzz
# programs): a NEW test port file goes in this list
add_library(ins_testport OBJECT drivers/test/port_test.c)
target_include_directories(ins_testport PUBLIC drivers/test)
target_link_libraries(ins_testport PUBLIC ins_port_api PRIVATE ins_build)
target_compile_definitions(ins_testport PRIVATE ${INS_POSIX_DEFS})

add_subdirectory(tools)
include(cmake/ins_install.cmake)       # cmake --install, cpack -G DEB
if(INS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(INS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(INS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
