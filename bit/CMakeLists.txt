# BIT (docs/bit.md): its own library beside the application stack; it uses
# the core (ins_config.h) and the interface code (msg.h) and nothing above.
# bit_priv.h is private; bit/include/bit.h is public. bit/inject/ is
# test-only (the ins_bit*/ins_bitfault_* images) and not in this library.
ins_firmware_lib(ins_bit ${CMAKE_CURRENT_SOURCE_DIR}
  SOURCES bit.c bit_crc.c bit_hooks.c bit_march.c
  DEPS ins_core ins_iface)

# The whole firmware, what a program of the INS links with its port
# (ins_link_port() in the top CMakeLists.txt).
add_library(ins_firmware INTERFACE)
target_link_libraries(ins_firmware INTERFACE ins_run ins_bit)
if(TARGET ins_control)
  target_link_libraries(ins_firmware INTERFACE ins_control)   # host only
endif()
