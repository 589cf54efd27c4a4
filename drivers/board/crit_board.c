/* crit_board.c - critical sections (port_crit.h): PRIMASK masks every
 * interrupt of configurable priority (the frame's SysTick, the link's and
 * the console's UART interrupts). Nestable: exit restores what enter saw. */
#include "port_crit.h"

port_crit_t port_crit_enter(void)
{
    uint32_t primask;
    __asm__ volatile("mrs %0, primask" : "=r"(primask));
    __asm__ volatile("cpsid i" ::: "memory");
    return primask;
}

void port_crit_exit(port_crit_t saved)
{
    if ((saved & 1u) == 0) {
        __asm__ volatile("cpsie i" ::: "memory");
    }
}
