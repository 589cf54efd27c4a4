# Host tools: the instruments of the INS (docs/architecture.md, "Tools and
# oracles"). Each tools/<name>/ is one program <name>, built when the
# option of its group is on (cmake/ins_groups.cmake), and linked with what
# it uses and no more: the interface code (ins_iface: frames, messages,
# the capture format), the host port's base (ins_posix_base: clocks, a pty
# pair, the pcapng file) and tools/lib. tools/elfcrc is the post-link step,
# built by cmake/ins_postlink.cmake.
#
# tools/lib is the library the tools and the benchmarks share (toollib.h:
# host code, never in the firmware); built only when one of them is.
file(GLOB toollib_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.c)
add_library(toollib STATIC EXCLUDE_FROM_ALL ${toollib_srcs})
target_link_libraries(toollib PUBLIC ins_iface PRIVATE ins_build)
target_compile_definitions(toollib PRIVATE ${INS_POSIX_DEFS})
target_include_directories(toollib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)

# tools/lib/ec is the EC core of the two ECs of the host, ecsim and soak
# (tl_ec.h): the 4.3 validation, the field checks, the INS's transfer being
# received. The INS never links it (an oracle does not share the code it
# judges); it links the interface code, as the INS does.
add_library(tl_ec STATIC EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/lib/ec/tl_ec.c)
target_include_directories(tl_ec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/ec)
target_link_libraries(tl_ec PUBLIC ins_iface)

# Every tools/<name>/ with C sources belongs to a group (or is elfcrc).
file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${tool_dirs})
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.c)
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND srcs AND NOT name STREQUAL "lib")
    ins_tool_option(${name} opt)
    if(NOT opt)
      message(FATAL_ERROR "tools/${name}: put it in a group in cmake/ins_groups.cmake")
    endif()
  endif()
endforeach()

# ins_tool(NAME LIBS...): tools/NAME/*.c as the program NAME, linked with
# LIBS, if its group is built.
function(ins_tool name)
  ins_tool_option(${name} opt)
  if(NOT opt OR opt STREQUAL "always")
    message(FATAL_ERROR "ins_tool(${name}): not a tool of a group (cmake/ins_groups.cmake)")
  endif()
  if(NOT ${opt})
    return()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.c)
  add_executable(${name} ${srcs})
  target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
  target_link_libraries(${name} PRIVATE ins_build ${ARGN})
  if(TARGET ins_version)          # --version (cmake/version.cmake)
    add_dependencies(${name} ins_version)
    target_include_directories(${name} PRIVATE ${INS_VERSION_DIR})
  endif()
endfunction()

# INS_BUILD_TOOLS
ins_tool(ecsim tl_ec toollib ins_iface ins_posix_base)    # + the monotonic clock
ins_tool(insmon toollib ins_iface ins_posix_base)   # + a pty pair, the pcapng file
ins_tool(soak tl_ec toollib ins_iface)
ins_tool(ins-demo toollib)                          # runs ins, ecsim, insmon
if(TARGET ins-demo)   # its report at the end (docs/report.md)
  target_compile_definitions(ins-demo PRIVATE INS_REPORT_PATH="${CMAKE_SOURCE_DIR}/tools/ins-report")
endif()

# INS_BUILD_ORACLES
# tracecheck reads the INS's own schedule table (src/app/ins_sched.c), whose
# rows name the application's tasks: it links the whole core, and with it
# the host port (never run: it only reads the table).
ins_tool(tracecheck)
if(TARGET tracecheck)
  ins_link_port(tracecheck ins_posix)
endif()
