/* ectest_board.c - the board image has no acceptance run of the EC (it
 * needs more RAM and flash than the mps2-an385 image has; cmake/board.cmake
 * leaves src/ectest/ectest*.c out): the schedule row `ectest` does nothing here,
 * exactly as it does on the host when no run was armed. */
#include "ectest.h"

void ectest_frame(uint64_t frame)
{
    (void)frame;
}
