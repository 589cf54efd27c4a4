/* timer_board.c - the minor-frame timer and the clocks on SysTick
 * (port_timer.h, port_clock.h).
 *
 * SysTick counts the 25 MHz CPU clock and interrupts every 64000 cycles
 * (2.56 ms). Its handler is the frame context: it runs the frame function
 * at BOARD_PRIO_FRAME, preempting the background (main loop) and preempted
 * by the link handler. The same interrupt is the time base: port_cycles()
 * = ticks x 64000 + the cycles into the current period, so frames can be
 * timed to the cycle (QEMU has no DWT cycle counter).
 *
 * The release latency of a frame is the counter's progress at the
 * handler's entry. A frame still running at the next tick makes that tick
 * pending: the next frame starts late (counted as a slip) but is not lost;
 * a frame longer than two periods would lose ticks (the executive counts
 * it as an overrun). Only real time: frames follow SysTick. */
#include <errno.h>
#include <string.h>

#include "board.h"
#include "port_clock.h"
#include "port_crit.h"
#include "port_timer.h"

static volatile uint32_t s_ticks;          /* SysTick interrupts since start */
static volatile bool s_running, s_stop, s_done;
static port_timer_cfg_t s_cfg;
static uint64_t s_next;                    /* number of the next frame */
static port_timer_stats_t s_stats;

#define TIMER0_CTRL BOARD_REG(0x40000000u)
#define TIMER0_VALUE BOARD_REG(0x40000004u)
#define TIMER0_RELOAD BOARD_REG(0x40000008u)

void board_stopwatch_start(void)
{
    TIMER0_CTRL = 0;
    TIMER0_RELOAD = 0xffffffffu;
    TIMER0_VALUE = 0xffffffffu;
    TIMER0_CTRL = 1u;        /* enable, system clock, no interrupt */
}

uint32_t board_stopwatch_cycles(void)
{
    return 0xffffffffu - TIMER0_VALUE;
}

void board_timebase_start(void)
{
    SYST_CSR = 0;
    SYST_RVR = BOARD_FRAME_CYCLES - 1u;
    SYST_CVR = 0;
    /* SysTick priority: bits 31:24 of SHPR3 */
    SCB_SHPR3 = (SCB_SHPR3 & 0x00ffffffu) | ((uint32_t)BOARD_PRIO_FRAME << 24);
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
}

void board_systick_isr(void)
{
    uint32_t into = BOARD_FRAME_CYCLES - 1u - SYST_CVR;   /* cycles since the tick */
    s_ticks++;
    if (!s_running) {
        return;
    }
    if (s_stop || (s_cfg.max_frames != 0u && s_next >= s_cfg.max_frames)) {
        s_running = false;
        s_done = true;
        return;
    }
    s_stats.released++;
    uint64_t lat_ns = (uint64_t)into * (1000000000u / BOARD_CPU_HZ);
    s_stats.lat_sum_ns += lat_ns;
    if (lat_ns > s_stats.lat_max_ns) {
        s_stats.lat_max_ns = lat_ns;
    }
    s_cfg.fn(s_cfg.ctx, s_next);
    s_next++;
    s_stats.run++;
    if ((SCB_ICSR & SCB_ICSR_PENDSTSET) != 0u) {
        s_stats.slips++;     /* the next tick came while this frame ran */
    }
}

int port_timer_start(const port_timer_cfg_t *cfg)
{
    if (cfg == NULL || cfg->fn == NULL || cfg->period_us != 2560u || s_running) {
        return -EINVAL;
    }
    if (cfg->mode != PORT_TIMER_REAL) {
        return -ENOTSUP;     /* the board runs frames on SysTick only */
    }
    port_crit_t c = port_crit_enter();     /* the SysTick handler reads these */
    s_cfg = *cfg;
    (void)memset(&s_stats, 0, sizeof s_stats);
    s_next = 0;
    s_stop = false;
    s_done = false;
    s_running = true;        /* the next tick runs frame 0 */
    port_crit_exit(c);
    return 0;
}

bool board_frames_running(void)
{
    return s_running;
}

void port_timer_stop(void)
{
    s_stop = true;
}

bool port_timer_done(void)
{
    return s_done;
}

int port_timer_join(void)
{
    while (!s_done) {
        board_wait_for_interrupt();
    }
    return 0;
}

void port_timer_get_stats(port_timer_stats_t *out)
{
    port_crit_t c = port_crit_enter();
    *out = s_stats;
    port_crit_exit(c);
}

int port_timer_latency_hist(uint64_t *bins, uint32_t nbins)
{
    (void)bins;
    (void)nbins;
    return -ENOTSUP;
}

/* ---- clocks ---- */

uint64_t port_cycles(void)
{
    for (;;) {
        uint32_t t1 = s_ticks;
        uint32_t pend1 = SCB_ICSR & SCB_ICSR_PENDSTSET;
        uint32_t v = SYST_CVR;
        uint32_t pend2 = SCB_ICSR & SCB_ICSR_PENDSTSET;
        uint32_t t2 = s_ticks;
        if (t1 != t2 || pend1 != pend2) {
            continue;        /* a tick came in between: read again */
        }
        /* a tick pending but not yet counted (masked, or inside the
         * SysTick handler) has wrapped the counter once */
        const uint32_t into = BOARD_FRAME_CYCLES - 1u - v;   /* cycles into the frame */
        uint64_t c = (uint64_t)t1 * BOARD_FRAME_CYCLES + into;
        return pend1 ? c + BOARD_FRAME_CYCLES : c;
    }
}

double port_cycles_per_us(void)
{
    return (double)BOARD_CPU_HZ / 1e6;
}

uint64_t port_clock_ns(void)
{
    return port_cycles() * (1000000000u / BOARD_CPU_HZ);
}

int port_gmt_ms_now(uint32_t *ms_of_day)
{
    (void)ms_of_day;
    return -ENOTSUP;         /* no wall clock on the board: --gmt, or 00:00:00 */
}

void port_yield(void)
{
}
