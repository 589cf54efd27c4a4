# Host-side helpers of the board tests, built in the board build's host
# tree (cmake/board.cmake -> INS_BOARD_HOST_HELPERS -> cmake/ins_postlink.cmake).
add_executable(board_tracecmp tracecmp.c)
target_link_libraries(board_tracecmp PRIVATE ins_build m)
