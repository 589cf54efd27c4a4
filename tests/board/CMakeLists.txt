# The board tests (label board): scripts that run the cross-compiled image
# under qemu-system-arm -M mps2-an385 and compare it with the host build of
# the same sources (build/board/host). Registered by cmake/board.cmake;
# the host build never reads this directory.
set(_board_tests
    boot_motion      # (a) boots, passes BIT, motion equals the host's
    link_pty         # UART1 through a pty: SOM in, NAK out
    ec_link          # (b) tools/ecsim enables and receives (skips without it)
    tresp            # T_RESP from the SOM leaving, 210 transfers
    bit_failures     # (c) each BIT failure on the board as on the host
    hardfault        # the HardFault handler reports and exits 5
    console          # UART0 line console: commands, alerts, QUIT
    ddiv             # the board's double division gives libgcc's bits
    budgets)         # flash, RAM and the stack rule against their budgets
foreach(_t ${_board_tests})
  add_test(NAME board.${_t}
           COMMAND ${CMAKE_COMMAND} -E env ${INS_BOARD_ENV}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.sh)
  set_tests_properties(board.${_t} PROPERTIES LABELS board TIMEOUT 600
                       SKIP_RETURN_CODE 77)
  # one that runs a host tool (ecsim) of a group not built is disabled
  ins_test_needs_tools(board.${_t} ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.sh)
endforeach()
