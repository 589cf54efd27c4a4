# The firmware's libraries, one per subsystem folder (docs/architecture.md,
# "Layers"), the same for the host and the board build. Each folder is
#   src/<sub>/*.c          its sources, listed here by name
#   src/<sub>/*.h          its private headers (PRIVATE include dir)
#   src/<sub>/include/*.h  its public headers (the only PUBLIC include dir)
# and links (PUBLIC) only the layers below it, so a lower layer that
# includes a higher layer's header does not compile (tests/layers/).
#
# A NEW FILE goes into the list of the library of its folder below; a new
# folder is a new ins_firmware_lib() call linking only what is under it.
#
# Bottom to top (each may use those before it in this list):
#   ins_port_api  include/port/ (port_*.h)      the platform's interface
#   ins_iface     src/iface   frames, messages, capture format (no deps)
#   ins_core      src/core    executive, time, ring, events, alerts, text
#   ins_link      src/link    word driver, tap, protocol, link counters
#   ins_model     src/model   parameters, motion, navigation
#   ins_outputs   src/outputs DX, trace, NMEA
#   ins_ectest    src/ectest  the EC acceptance run (board: a stub)
#   ins_app       src/app     the INS, its schedule, commands, run-time BIT
#   ins_console   src/console the operator console
#   ins_run       src/run     the composition root's run loop
#   ins_control   src/control the control port's parser and JSON (host)
#   (ins_bit      bit/        BIT: core + iface only, beside the stack)

add_library(ins_port_api INTERFACE)
target_include_directories(ins_port_api INTERFACE ${CMAKE_SOURCE_DIR}/include/port)

# ins_firmware_lib(NAME DIR SOURCES a.c b.c ... DEPS lib ...)
function(ins_firmware_lib name dir)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  set(srcs "")
  foreach(s ${F_SOURCES})
    if(IS_ABSOLUTE ${s})
      list(APPEND srcs ${s})
    else()
      list(APPEND srcs ${dir}/${s})
    endif()
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${dir}/include PRIVATE ${dir})
  target_link_libraries(${name} PUBLIC ${F_DEPS} PRIVATE ins_build)
  ins_coverage_instrument(${name})
  if(INS_TARGET STREQUAL "board")
    # each object's frame sizes (.su beside the object), read by
    # tests/board/stack_usage.py for the worst-case stack
    target_compile_options(${name} PRIVATE -fstack-usage)
  endif()
endfunction()

set(S ${CMAKE_CURRENT_SOURCE_DIR})
ins_firmware_lib(ins_iface ${S}/iface
  SOURCES pio_frame.c msg.c pcapng.c
  DEPS m)
ins_firmware_lib(ins_core ${S}/core
  SOURCES exec.c simtime.c ring.c evt.c alert.c txt.c
  DEPS ins_port_api m)
if(INS_TARGET STREQUAL "board")
  # the board's sizes for 24 KiB of RAM: the overlay of ins_config.h
  # (cmake/board.cmake), seen by every user of ins_config.h
  target_compile_definitions(ins_core PUBLIC ${INS_BOARD_DEFS})
endif()
ins_firmware_lib(ins_link ${S}/link
  SOURCES pio.c pio_tap.c proto.c linkstat.c
  DEPS ins_core ins_iface)
ins_firmware_lib(ins_model ${S}/model
  SOURCES param.c motion.c nav.c errm.c
  DEPS ins_core)
ins_firmware_lib(ins_outputs ${S}/outputs
  SOURCES dx.c trace.c nmea.c nmea_feed.c
  DEPS ins_model ins_core)
if(INS_TARGET STREQUAL "board")
  # The acceptance run needs over 100 KiB of RAM for its evidence and
  # 20 KiB of flash: not in the board's image. drivers/board/ectest_board.c
  # gives its schedule row a body that does nothing (docs/ec-acceptance.md).
  set(INS_ECTEST_SOURCES ${CMAKE_SOURCE_DIR}/drivers/board/ectest_board.c)
else()
  set(INS_ECTEST_SOURCES ectest.c ectest_judge.c ectest_report.c ectest_xfer.c)
endif()
ins_firmware_lib(ins_ectest ${S}/ectest
  SOURCES ${INS_ECTEST_SOURCES}
  DEPS ins_link ins_core ins_iface)
ins_firmware_lib(ins_app ${S}/app
  SOURCES ins.c ins_sched.c cmd.c cmd_script.c rtbit.c
  DEPS ins_ectest ins_outputs ins_model ins_link ins_core ins_iface)
ins_firmware_lib(ins_console ${S}/console
  SOURCES con.c con_edit.c con_screen.c
  DEPS ins_app)
ins_firmware_lib(ins_run ${S}/run
  SOURCES run.c
  DEPS ins_console ins_app)
# the control port's portable part (its line parser, the JSON it answers
# with; the sockets are the host's, drivers/posix/ctl_posix.c): beside the
# run loop, over the console (whose typed lines it shares) and the INS
# (a host feature: the board keeps its line console and does not build it)
if(NOT INS_TARGET STREQUAL "board")
  ins_firmware_lib(ins_control ${S}/control
    SOURCES ctl.c
    DEPS ins_console ins_app)
endif()

if(INS_TARGET STREQUAL "board")
  # Flash (128 KiB) is nearly full: the code that runs at an operator's
  # pace or once a second is built for size (docs/board.md, "Budgets"): the
  # command interpreter, the parameter database, the console (background)
  # and the error model's step (a few dozen operations a slice, 1 Hz).
  set_source_files_properties(app/cmd.c model/errm.c console/con.c console/con_screen.c
                              model/param.c PROPERTIES COMPILE_OPTIONS -Os)
endif()
