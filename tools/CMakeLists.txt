# Host tools. tools/lib is the library the tools and the benchmarks share
# (toollib.h: host code, never in the firmware); every other tools/<name>/
# with C sources is one program <name>, linked with it and with the shared
# message, frame and protocol code of ins_core (only the objects a tool
# references are linked).
file(GLOB toollib_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.c)
add_library(toollib STATIC ${toollib_srcs})
target_compile_definitions(toollib PRIVATE ${INS_POSIX_DEFS})
target_include_directories(toollib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib
                           ${CMAKE_SOURCE_DIR}/include)

file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(REMOVE_ITEM tool_dirs ${CMAKE_CURRENT_SOURCE_DIR}/lib)
foreach(dir ${tool_dirs})
  if(IS_DIRECTORY ${dir})
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.c)
    if(srcs)
      get_filename_component(name ${dir} NAME)
      add_executable(${name} ${srcs})
      target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/include)
      target_link_libraries(${name} PRIVATE toollib)
      # the group: a tool that reads the schedule table pulls the frame code
      ins_link_port(${name} ins_posix)
    endif()
  endif()
endforeach()
