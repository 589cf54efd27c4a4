# Benchmarks: programs and scripts that print figures. Never run by ctest;
# built when INS_BUILD_BENCH is on. Each bench/*.c is one program, linked
# with the tools' library (toollib.h) and with what it measures: the ones
# that run the INS's own code link the core and the host port, the link
# benchmarks only the interface code and the host port's base (clocks, pty).
set(bench_of_the_core bench_cmd core_latency)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
  target_link_libraries(${name} PRIVATE ins_build toollib)
  if(name IN_LIST bench_of_the_core)
    ins_link_port(${name} ins_posix)
  else()
    target_link_libraries(${name} PRIVATE ins_iface ins_posix_base)
  endif()
endforeach()
