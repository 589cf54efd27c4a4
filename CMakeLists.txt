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

add_compile_options(-Wall -Wextra -Werror -Wshadow -Wstrict-prototypes
                    -Wmissing-prototypes -Wno-unused-parameter)
if(INS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(INS_TSAN)
  if(INS_SANITIZE)
    message(FATAL_ERROR "INS_TSAN and INS_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

include(cmake/ins_sources.cmake)

# ---- coverage (preset coverage, tools/coverage-report.sh) -------------------
# Only the firmware (ins_core and ins_iface: src/, bit/) is instrumented; every program
# links libgcov. -O0 keeps one branch per source condition.
if(INS_COVERAGE)
  add_compile_options(-O0)
  add_link_options(--coverage -Wl,-T,${CMAKE_SOURCE_DIR}/cmake/coverage_march.ld)
endif()
function(ins_coverage_instrument target)
  if(INS_COVERAGE)
    target_compile_options(${target} PRIVATE --coverage)
  endif()
endfunction()
# ---- end coverage -----------------------------------------------------------

if(INS_TARGET STREQUAL "board")
  include(cmake/board.cmake)
  return()
endif()

# ---- host build -----------------------------------------------------------
# POSIX feature set for the drivers and tools (src/ stays plain C11).
set(INS_POSIX_DEFS _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE _GNU_SOURCE)

# ---- libraries (docs/architecture.md, "Layers") ----------------------------
# ins_iface: the interface code (frames, messages, the capture format;
# cmake/ins_sources.cmake), linked by ins_core and by the tools.
add_library(ins_iface STATIC ${INS_IFACE_SOURCES})
target_include_directories(ins_iface PUBLIC include)
target_link_libraries(ins_iface PUBLIC m)

add_library(ins_core STATIC ${INS_APP_SOURCES})
target_include_directories(ins_core PUBLIC include)
target_link_libraries(ins_core PUBLIC ins_iface m)
# the firmware is ins_core and ins_iface together (src/, bit/)
ins_coverage_instrument(ins_iface)
ins_coverage_instrument(ins_core)

# ins_core calls the port headers and the port calls back into ins_core
# (pio_rx_isr): link each program with the pair as one rescanned group.
function(ins_link_port target port)
  target_link_libraries(${target} PRIVATE "$<LINK_GROUP:RESCAN,ins_core,${port}>" m)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/include)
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
target_include_directories(ins_posix_base PUBLIC include drivers/posix)
target_link_libraries(ins_posix_base PUBLIC ins_iface)

# ins_posix: the rest of the host port (timer and frame thread, mask, link,
# console, DX files, outputs).
file(GLOB INS_POSIX_SOURCES CONFIGURE_DEPENDS drivers/posix/*.c)
list(FILTER INS_POSIX_SOURCES EXCLUDE REGEX
     ".*/(main_posix|cycles_[a-z0-9_]+|clock_posix|pty_posix|pcap_posix)\\.c$")
# --version of ins, ecsim, insmon: git describe at every build
# (cmake/version.cmake), into generated/ins_version.h
set(INS_VERSION_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(ins_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${INS_VERSION_DIR}/ins_version.h
          -DFALLBACK=${PROJECT_VERSION}-nogit -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${INS_VERSION_DIR}/ins_version.h
  COMMENT "version: git describe")
add_library(ins_posix STATIC ${INS_POSIX_SOURCES})
add_dependencies(ins_posix ins_version)
target_include_directories(ins_posix PRIVATE ${INS_VERSION_DIR})
target_compile_definitions(ins_posix PRIVATE ${INS_POSIX_DEFS})
target_include_directories(ins_posix PUBLIC include drivers/posix)
target_link_libraries(ins_posix PUBLIC ins_posix_base pthread rt)
find_package(Curses)
if(CURSES_FOUND)
  target_include_directories(ins_posix PRIVATE ${CURSES_INCLUDE_DIRS})
  target_link_libraries(ins_posix PUBLIC ${CURSES_LIBRARIES})
  target_compile_definitions(ins_posix PRIVATE INS_HAVE_CURSES=1)
endif()

add_executable(ins drivers/posix/main_posix.c)
target_compile_definitions(ins PRIVATE ${INS_POSIX_DEFS})
# PIE keeps the mapped text identical to the file, so the BIT CRC matches.
set_target_properties(ins PROPERTIES POSITION_INDEPENDENT_CODE ON)
ins_link_port(ins ins_posix)
include(cmake/ins_postlink.cmake OPTIONAL)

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
  file(GLOB INS_TESTPORT_SOURCES CONFIGURE_DEPENDS drivers/test/*.c)
  add_library(ins_testport STATIC ${INS_TESTPORT_SOURCES})
  target_include_directories(ins_testport PUBLIC include drivers/test)
  target_compile_definitions(ins_testport PRIVATE ${INS_POSIX_DEFS})
  add_subdirectory(tests)
endif()
