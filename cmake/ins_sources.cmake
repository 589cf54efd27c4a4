# The portable firmware: everything in src/ and bit/ builds unchanged for
# the host and for the board.
file(GLOB INS_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_LIST_DIR}/../src/*.c
     ${CMAKE_CURRENT_LIST_DIR}/../bit/*.c)

# The interface code, a subset of the above (docs/architecture.md, "Layers"):
# what crosses the EC link and how it is recorded - the word frames
# (pio_frame.c), the messages (msg.c) and the link capture format
# (pcapng.c). Pure C11: no port, no state, no stdio, no allocation. The
# host build makes it a library of its own, ins_iface, that ins_core and the
# tools link; the board build keeps it inside its one ins_core (the same
# sources, cmake/board.cmake). proto.c is not in it: it is the INS's own
# side of the protocol (it raises alerts and events and takes the mask,
# port_crit.h), and the tools that speak the protocol (ecsim, soak) carry
# an EC side of their own on purpose - an oracle does not share the code
# it checks.
set(INS_IFACE_NAMES pio_frame msg pcapng)
set(INS_IFACE_SOURCES ${INS_CORE_SOURCES})
list(JOIN INS_IFACE_NAMES "|" _ins_iface_re)
list(FILTER INS_IFACE_SOURCES INCLUDE REGEX "/src/(${_ins_iface_re})\\.c$")
# The rest: the application, the protocol, the word driver, BIT, console, DX.
set(INS_APP_SOURCES ${INS_CORE_SOURCES})
list(FILTER INS_APP_SOURCES EXCLUDE REGEX "/src/(${_ins_iface_re})\\.c$")
