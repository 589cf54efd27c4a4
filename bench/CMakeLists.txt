# Benchmarks: programs and scripts that print figures. Never run by ctest.
# Each bench/*.c is one program, linked with the tools' library (toollib.h).
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
  target_link_libraries(${name} PRIVATE toollib)
  ins_link_port(${name} ins_posix)
endforeach()
