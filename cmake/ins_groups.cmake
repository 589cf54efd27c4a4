# Which instruments are built (options in the top CMakeLists.txt; included
# by it for the host and the board build alike). docs/architecture.md,
# "Tools and oracles", says what each one is and what it links.
#
#   INS_BUILD_TOOLS    tools/ecsim, insmon, ins-demo, soak: the external
#                      computer, the link monitor, the demo, the soak
#   INS_BUILD_ORACLES  tools/tracecheck: the trace checked against the model
#   INS_BUILD_BENCH    bench/: programs that print figures
#
# tools/elfcrc is no instrument: it is the post-link step of the INS
# (cmake/ins_postlink.cmake), always built with the host INS.

# ins-demo runs ecsim and insmon: the three stay in one group
set(INS_GROUP_TOOLS ecsim insmon ins-demo soak)
set(INS_GROUP_ORACLES tracecheck)

# ins_tool_option(NAME OUT): OUT = the option that builds tools/NAME,
# "always" for elfcrc, "" for a name that is no tool.
function(ins_tool_option name out)
  if(name STREQUAL "elfcrc")
    set(${out} always PARENT_SCOPE)
  elseif(name IN_LIST INS_GROUP_TOOLS)
    set(${out} INS_BUILD_TOOLS PARENT_SCOPE)
  elseif(name IN_LIST INS_GROUP_ORACLES)
    set(${out} INS_BUILD_ORACLES PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

# ins_test_needs_tools(TEST SCRIPT): disable TEST, with a line at configure
# time, when SCRIPT runs a tool whose group is off, so that ctest says
# "Disabled" instead of failing on a missing (or stale) program. What a
# script runs is read from the script itself: every tool it names as
# $INS_BUILD_DIR/tools/NAME or $INS_HOST_DIR/tools/NAME, in its own text or
# in a file it sources from its folder (". .../link_lib.bash").
function(ins_test_needs_tools test script)
  get_filename_component(dir ${script} DIRECTORY)
  file(READ ${script} text)
  file(STRINGS ${script} sourced REGEX "^[ \t]*\\.[ \t]")
  foreach(line ${sourced})
    if(line MATCHES "/([A-Za-z0-9_.-]+)\"?[ \t]*$")
      set(lib ${dir}/${CMAKE_MATCH_1})
      if(EXISTS ${lib})
        file(READ ${lib} libtext)
        string(APPEND text "${libtext}")
      endif()
    endif()
  endforeach()
  string(REGEX MATCHALL "(BUILD|HOST)_DIR}?/tools/[a-z][a-z0-9-]*" uses "${text}")
  set(tools "")
  set(opts "")
  foreach(use ${uses})
    string(REGEX REPLACE ".*/tools/" "" name "${use}")
    ins_tool_option(${name} opt)
    if(opt AND NOT opt STREQUAL "always" AND NOT ${opt})
      list(APPEND tools tools/${name})
      list(APPEND opts ${opt}=OFF)
    endif()
  endforeach()
  if(tools)
    list(REMOVE_DUPLICATES tools)
    list(REMOVE_DUPLICATES opts)
    list(JOIN tools ", " tools)
    list(JOIN opts ", " opts)
    set_tests_properties(${test} PROPERTIES DISABLED TRUE)
    message(STATUS "${test}: disabled, it runs ${tools} (${opts})")
  endif()
endfunction()
