/* crit_board.c - critical sections (port_crit.h): PRIMASK masks every
 * interrupt of configurable priority (the frame's SysTick, the link's and
 * the console's UART interrupts). Nestable: exit restores what enter saw.
 *
 * Only the frame (SysTick) and the link handlers it preempts may mask;
 * the background (thread mode) may only before the frames start or after
 * they stop. A debug build checks it. */
#include <assert.h>

#include "board.h"
#include "port_crit.h"

#ifndef NDEBUG
static bool crit_allowed(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    return (ipsr & 0x1FFu) != 0u || !board_frames_running();
}
#endif

port_crit_t port_crit_enter(void)
{
    assert(crit_allowed() && "port_crit outside the frame context");
    uint32_t primask;
    __asm__ volatile("mrs %0, primask" : "=r"(primask));
    __asm__ volatile("cpsid i" ::: "memory");
    return primask;
}

void port_crit_exit(port_crit_t saved)
{
    if ((saved & 1u) == 0u) {
        __asm__ volatile("cpsie i" ::: "memory");
    }
}
