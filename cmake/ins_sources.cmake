# The portable firmware: everything in src/ and bit/ builds unchanged for
# the host and for the board.
file(GLOB INS_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_LIST_DIR}/../src/*.c
     ${CMAKE_CURRENT_LIST_DIR}/../bit/*.c)
