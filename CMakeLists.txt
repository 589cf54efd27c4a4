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
# Only the firmware (ins_core: src/, bit/) is instrumented; every program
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

add_library(ins_core STATIC ${INS_CORE_SOURCES})
target_include_directories(ins_core PUBLIC include)
target_link_libraries(ins_core PUBLIC m)
ins_coverage_instrument(ins_core)

# ins_core calls the port headers and the port calls back into ins_core
# (pio_rx_isr): link each program with the pair as one rescanned group.
function(ins_link_port target port)
  target_link_libraries(${target} PRIVATE "$<LINK_GROUP:RESCAN,ins_core,${port}>" m)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/include)
endfunction()

file(GLOB INS_POSIX_SOURCES CONFIGURE_DEPENDS drivers/posix/*.c)
list(FILTER INS_POSIX_SOURCES EXCLUDE REGEX ".*/(main_posix|cycles_[a-z0-9_]+)\\.c$")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND INS_POSIX_SOURCES drivers/posix/cycles_x86_64.c)
else()
  list(APPEND INS_POSIX_SOURCES drivers/posix/cycles_generic.c)
endif()
add_library(ins_posix STATIC ${INS_POSIX_SOURCES})
target_compile_definitions(ins_posix PRIVATE ${INS_POSIX_DEFS})
target_include_directories(ins_posix PUBLIC include drivers/posix)
target_link_libraries(ins_posix PUBLIC pthread rt)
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
add_subdirectory(bench)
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
