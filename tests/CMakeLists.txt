# Every tests/<suite>/test_*.c is one program and one ctest case labelled
# <suite> (unit, conformance); tests/e2e/*.sh run the real programs (e2e).
add_library(tcheck STATIC common/tcheck.c)
target_include_directories(tcheck PUBLIC common)
target_link_libraries(tcheck PRIVATE ins_build)
# the scripted external computer of the conformance suite
add_library(tharness STATIC common/echarness.c)
target_include_directories(tharness PUBLIC common ${CMAKE_SOURCE_DIR}/drivers/test)
target_link_libraries(tharness PUBLIC ins_firmware PRIVATE ins_build)

function(ins_add_c_tests suite)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/test_*.c)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    set(exe ${suite}_${name})
    add_executable(${exe} ${src})
    target_link_libraries(${exe} PRIVATE tharness tcheck)
    ins_link_port(${exe} ins_testport)
    add_test(NAME ${suite}.${name} COMMAND ${exe})
    set_tests_properties(${suite}.${name} PROPERTIES LABELS ${suite} TIMEOUT 300)
  endforeach()
endfunction()

ins_add_c_tests(unit)
# the EC core of the instruments (tools/lib/ec): host code of the tools,
# tested here, never linked into the INS
target_link_libraries(unit_test_tl_ec PRIVATE tl_ec)
ins_add_c_tests(conformance)

# The preload beside libfiu's POSIX wrappers that fault_syscalls.sh uses
# (openat, arming after start-up). Built without sanitizers: it is loaded
# into the INS ahead of the executable (docs/reliability.md).
find_library(INS_FIU_LIB fiu)
find_path(INS_FIU_INC fiu-control.h)
if(INS_FIU_LIB AND INS_FIU_INC)
  add_library(fault_shim MODULE e2e/fault_shim.c)
  target_include_directories(fault_shim PRIVATE ${INS_FIU_INC})
  target_link_libraries(fault_shim PRIVATE ins_warnings)   # no sanitizer: see above
  target_compile_options(fault_shim PRIVATE -fno-sanitize=all)
  target_link_options(fault_shim PRIVATE -fno-sanitize=all)
  target_link_libraries(fault_shim PRIVATE ${INS_FIU_LIB} ${CMAKE_DL_LIBS})
endif()

# End-to-end: scripts get the build's programs as environment variables.
file(GLOB e2e_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh)
foreach(script ${e2e_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME e2e.${name} COMMAND bash ${script})
  # real time on a shared machine: one at a time, never beside another test
  set_tests_properties(e2e.${name} PROPERTIES LABELS e2e TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "INS_BIN=$<TARGET_FILE:ins>;INS_BUILD_DIR=${CMAKE_BINARY_DIR};INS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  # a script that runs a tool of a group not built is disabled (cmake/ins_groups.cmake)
  ins_test_needs_tools(e2e.${name} ${script})
endforeach()
# the acceptance run's fault table: six runs of about 25 s, each retried on
# a host that stalls (up to three attempts)
if(TEST e2e.ectest_faults)
  set_tests_properties(e2e.ectest_faults PROPERTIES TIMEOUT 900)
endif()

include(coverage.cmake)   # the coverage preset: zero the counters first

# The layers as the compiler sees them (tests/layers/layers.sh,
# docs/architecture.md): each library's include path, as CMake compiles it,
# into layers/<lib>.inc; the script checks it against the layer rule.
set(_layer_libs ins_port_api ins_iface ins_core ins_link ins_model ins_outputs
    ins_ectest ins_app ins_console ins_run ins_control ins_bit ins_posix ins_testport)
foreach(_l ${_layer_libs})
  if(_l STREQUAL "ins_port_api")
    set(_p INTERFACE_INCLUDE_DIRECTORIES)
  else()
    set(_p INCLUDE_DIRECTORIES)
  endif()
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/layers/${_l}.inc
       CONTENT "$<JOIN:$<TARGET_PROPERTY:${_l},${_p}>,\n>\n")
endforeach()
foreach(_case matrix example)
  add_test(NAME layers.${_case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/layers.sh ${CMAKE_C_COMPILER}
                   ${CMAKE_BINARY_DIR}/layers ${CMAKE_SOURCE_DIR} ${_case})
  set_tests_properties(layers.${_case} PROPERTIES LABELS "layers" TIMEOUT 120)
endforeach()
