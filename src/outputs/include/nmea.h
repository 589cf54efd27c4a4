/* nmea.h - NMEA 0183 sentences of the INS's state (ins --nmea): pure
 * formatting into a caller's buffer, no stdio, integer rounding (the same
 * bytes on every target). Background code: the frame context samples the
 * state (nmea_feed.h), the background formats the sentences of each sample.
 *
 * Every sentence is "$" body "*" two upper-case hex digits of the XOR of the
 * body, then "\r\n", at most 82 characters in all. Resolutions: time 1 ms
 * (hhmmss.sss), latitude and longitude 1e-6 minute (1.7e-8 deg), angles
 * 0.01 deg, speeds 0.01 kt (and 0.01 km/h), rate of turn 0.01 deg/min,
 * heave 0.01 m. A value that is not finite becomes an empty (null) field. */
#ifndef NMEA_H
#define NMEA_H

#include <stddef.h>
#include <stdint.h>

#define NMEA_MAX_CHARS 82u          /* "$" to "\n" inclusive */
#define NMEA_BUF_LEN (NMEA_MAX_CHARS + 1u)

/* rate flags of a sample */
#define NMEA_RATE_10HZ 0x01u        /* attitude group: PASHR, HDT, ROT, PTNTHTM */
#define NMEA_RATE_1HZ 0x02u         /* navigation group: GGA, RMC, VTG, ZDA, VHW */

/* One sample of the INS state, taken in the frame whose GMT it carries. */
typedef struct {
    uint64_t frame;
    uint32_t gmt_ms;            /* GMT of the frame, ms of day */
    int32_t day;                /* the UTC date of that GMT, days since 1970-01-01 */
    uint8_t rate;               /* NMEA_RATE_* */
    uint8_t nav_mode;           /* nav_mode_t (nav.h): the mode table's row */
    double lat_deg, lon_deg;    /* + north, + east */
    double speed_kt;            /* the ship's speed: over ground and through water
                                 * (the motion model has no current) */
    double course_deg;          /* the ship's course: course over ground */
    double heading_deg;         /* true heading */
    double heading_rate_dps;    /* + clockwise */
    double roll_deg;            /* + starboard down */
    double pitch_deg;           /* + bow up */
    double heave_ft;            /* + up */
    double roll_sigma_deg, pitch_sigma_deg, hdg_sigma_deg;  /* one sigma (nav.h) */
} nmea_sample_t;

/* The one table from the INS's navigation mode to every validity field
 * (docs/nmea-pcap.md, the navigation state): RMC status, the FAA mode of
 * RMC and VTG, GGA's
 * quality, PASHR's GNSS and INS flags, ROT's status. */
typedef struct {
    char rmc_status;            /* 'A' valid only with mode A or D (NMEA 4.x) */
    char faa_mode;              /* RMC field 12, VTG field 9 */
    char gga_quality;           /* '0' invalid, '1' GPS, '6' estimated */
    char pashr_gnss;            /* '0' no GNSS position, '1' non-RTK fix */
    char pashr_ins;             /* '0' not aligned, '1' aligned */
    char rot_status;            /* 'A' valid, 'V' not */
} nmea_mode_row_t;

/* The row of a nav_mode_t; a value that is no mode gets ALIGNING's (an
 * INS that does not know its mode claims nothing). */
const nmea_mode_row_t *nmea_mode_row(uint8_t nav_mode);

typedef enum {
    NMEA_PASHR = 0,     /* attitude: time, heading, roll, pitch, heave */
    NMEA_GGA,           /* fix: time, position, quality (the mode table) */
    NMEA_RMC,           /* time, position, speed and course over ground, date */
    NMEA_VTG,           /* course and speed over ground */
    NMEA_ZDA,           /* time and date */
    NMEA_VHW,           /* heading and speed through water */
    NMEA_HDT,           /* true heading */
    NMEA_ROT,           /* rate of turn, deg/min, - to port */
    NMEA_PTNTHTM,       /* heading, pitch, roll: the attitude gpsd 3.22 reports */
    NMEA_COUNT
} nmea_id_t;

/* XOR of the n characters of a sentence body (between '$' and '*'). */
uint8_t nmea_checksum(const char *body, size_t n);
/* Sentence id of a sample into buf (with "\r\n" and a NUL). Returns its
 * length, -EINVAL for an unknown id, -ENOSPC when buf is too small (buf
 * then holds ""). */
int nmea_format(nmea_id_t id, const nmea_sample_t *s, char *buf, size_t len);
/* The sentences of a sample, in the order they go out: PASHR first, then
 * (on the second) GGA RMC VTG ZDA VHW, then HDT ROT PTNTHTM. The order
 * matters to gpsd, which ends a reporting cycle on the last time-stamped
 * sentence before the time changes (see docs/nmea-pcap.md). Returns the
 * count written to out. */
int nmea_plan(const nmea_sample_t *s, nmea_id_t out[NMEA_COUNT]);
/* "PASHR", "GGA", ... */
const char *nmea_name(nmea_id_t id);

/* Field helpers, exposed for the tests. Each writes a NUL-terminated field
 * (or fields) and returns its length, or -ENOSPC. */
/* "ddmm.mmmmmm,N" / "dddmm.mmmmmm,E"; the hemisphere of a value that rounds
 * to zero is N (E). */
int nmea_fmt_lat(char *buf, size_t len, double deg);
int nmea_fmt_lon(char *buf, size_t len, double deg);
/* v rounded to `decimals` (0..6) places, ties away from zero, "-" only when
 * the rounded value is not zero; "" when v is not finite. */
int nmea_fmt_fixed(char *buf, size_t len, double v, int decimals);
/* An angle wrapped to [0, 360) after rounding to 2 decimals ("0.00", never
 * "360.00"). */
int nmea_fmt_angle(char *buf, size_t len, double deg);
/* Days since 1970-01-01 to the civil date (proleptic Gregorian). */
void nmea_civil_date(int32_t day, int *year, int *month, int *mday);

#endif
