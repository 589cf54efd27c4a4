# Host tools: every tools/<name>/ with C sources is one program <name>,
# linked with the shared message, frame and protocol code of ins_core
# (only the objects a tool references are linked).
file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${tool_dirs})
  if(IS_DIRECTORY ${dir})
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.c)
    if(srcs)
      get_filename_component(name ${dir} NAME)
      add_executable(${name} ${srcs})
      target_compile_definitions(${name} PRIVATE ${INS_POSIX_DEFS})
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/include)
      # the group: a tool that reads the schedule table pulls the frame code
      ins_link_port(${name} ins_posix)
    endif()
  endif()
endforeach()
