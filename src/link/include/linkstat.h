/* linkstat.h - every counter of the link by one name, in one order: the
 * word driver's (pio.h) and the protocol's (proto.h). interface.md 1.1: every
 * anomaly is counted and visible; SHOW LINK, the console's link page and
 * the exit summary all list them from here. Pure: no stdio, any context. */
#ifndef LINKSTAT_H
#define LINKSTAT_H

#include <stdint.h>

#include "pio.h"
#include "proto.h"

typedef struct {
    const char *name;      /* upper case, at most LINKSTAT_NAME_MAX characters */
    uint32_t value;
} linkstat_t;

#define LINKSTAT_COUNT 32
#define LINKSTAT_NAME_MAX 16

/* Fill out[0 .. LINKSTAT_COUNT) from the two counter sets. */
void linkstat_list(const proto_counters_t *p, const pio_counters_t *io,
                   linkstat_t out[LINKSTAT_COUNT]);
/* Counter i (0 .. LINKSTAT_COUNT-1) alone: no array (a frame's stack). */
linkstat_t linkstat_get(const proto_counters_t *p, const pio_counters_t *io, int i);

#endif
