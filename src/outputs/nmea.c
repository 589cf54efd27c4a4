/* nmea.c - NMEA 0183 sentences (see nmea.h). Background code, no stdio:
 * every number is rounded to an integer count of its resolution and written
 * digit by digit, so that the host and the board print the same bytes. */
#include "nmea.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "nav.h"
#include "txt.h"

#define FT_TO_M 0.3048
#define KT_TO_KMH 1.852

/* ---- text: the bounded writer of txt.h (a sentence that does not fit is
 * refused, never cut) ---- */

static const uint64_t k_pow10[] = {1, 10, 100, 1000, 10000, 100000, 1000000};

/* |v| as a count of 10^-decimals, rounded half away from zero; the caller
 * has checked that v is finite and not absurdly large */
static uint64_t counts(double v, int decimals)
{
    return (uint64_t)llround(fabs(v) * (double)k_pow10[decimals]);
}

/* Fixed-point v: "" if not finite (a null field). */
static void put_fixed(txt_buf_t *o, double v, int decimals, int int_digits)
{
    if (!isfinite(v) || fabs(v) > 1e12) {
        return;
    }
    uint64_t u = counts(v, decimals);
    if (v < 0.0 && u != 0u) {
        txt_put_c(o, '-');
    }
    txt_put_u(o, u / k_pow10[decimals], (unsigned)int_digits);
    if (decimals > 0) {
        txt_put_c(o, '.');
        txt_put_u(o, u % k_pow10[decimals], (unsigned)decimals);
    }
}

/* An angle in [0, 360) to 0.01 deg: wrapped after rounding. */
static void put_angle(txt_buf_t *o, double deg)
{
    if (!isfinite(deg)) {
        return;
    }
    double r = fmod(deg, 360.0);
    if (r < 0.0) {
        r += 360.0;
    }
    uint64_t u = (uint64_t)llround(r * 100.0);
    if (u >= 36000u) {
        u -= 36000u;
    }
    txt_put_u(o, u / 100u, 1u);
    txt_put_c(o, '.');
    txt_put_u(o, u % 100u, 2u);
}

/* degrees to (d)ddmm.mmmmmm,H with the carry of rounding into degrees */
static void put_latlon(txt_buf_t *o, double deg, int deg_digits, char pos, char neg)
{
    if (!isfinite(deg) || fabs(deg) > 360.0) {
        txt_put_c(o, ',');      /* both fields null */
        return;
    }
    uint64_t u = (uint64_t)llround(fabs(deg) * 60e6);   /* 1e-6 minute */
    txt_put_u(o, u / 60000000u, (unsigned)deg_digits);
    uint64_t rem = u % 60000000u;
    txt_put_u(o, rem / 1000000u, 2u);
    txt_put_c(o, '.');
    txt_put_u(o, rem % 1000000u, 6u);
    txt_put_c(o, ',');
    txt_put_c(o, (char)(deg < 0.0 && u != 0u ? neg : pos));
}

static void put_time(txt_buf_t *o, uint32_t ms)
{
    ms %= 86400000u;
    txt_put_u(o, ms / 3600000u, 2u);
    txt_put_u(o, ms / 60000u % 60u, 2u);
    txt_put_u(o, ms / 1000u % 60u, 2u);
    txt_put_c(o, '.');
    txt_put_u(o, ms % 1000u, 3u);
}

/* v with its sign always written ("+0.00" for a rounded zero: NovAtel's
 * PASHR form), "" if not finite */
static void put_signed(txt_buf_t *o, double v, int decimals)
{
    if (!isfinite(v) || fabs(v) > 1e12) {
        return;
    }
    uint64_t u = counts(v, decimals);
    txt_put_c(o, (v < 0.0 && u != 0u) ? '-' : '+');
    txt_put_u(o, u / k_pow10[decimals], 1u);
    txt_put_c(o, '.');
    txt_put_u(o, u % k_pow10[decimals], (unsigned)decimals);
}

/* a PASHR accuracy: 0.000 to 9.999 deg (the field's width: a larger
 * sigma is written as 9.999, "at least") */
static void put_sigma(txt_buf_t *o, double v)
{
    if (isfinite(v) != 0) {
        put_fixed(o, v < 0.0 ? 0.0 : (v > 9.999 ? 9.999 : v), 3, 1);
    }
}

/* ---- the mode table (docs/nmea-pcap.md, "The navigation state") ---- */

static const nmea_mode_row_t k_mode_rows[NAV_MODE_COUNT] = {
    [NAV_ALIGNING] = {'V', 'N', '0', '0', '0', 'V'},
    [NAV_AIDED] = {'A', 'A', '1', '1', '1', 'A'},
    [NAV_UNAIDED] = {'V', 'E', '6', '0', '1', 'A'},
};

const nmea_mode_row_t *nmea_mode_row(uint8_t nav_mode)
{
    return &k_mode_rows[nav_mode < (uint8_t)NAV_MODE_COUNT ? nav_mode : (uint8_t)NAV_ALIGNING];
}

/* ---- public helpers ---- */

uint8_t nmea_checksum(const char *body, size_t n)
{
    uint8_t x = 0;
    for (size_t i = 0; i < n; i++) {
        x ^= (uint8_t)body[i];
    }
    return x;
}

void nmea_civil_date(int32_t day, int *year, int *month, int *mday)
{
    /* days to civil (H. Hinnant's algorithm), era of 400 years */
    int64_t z = (int64_t)day + 719468;
    int64_t era = (z >= 0 ? z : z - 146096) / 146097;
    int64_t doe = z - era * 146097;
    int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    int64_t y = yoe + era * 400;
    int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    int64_t mp = (5 * doy + 2) / 153;
    int64_t d = doy - (153 * mp + 2) / 5 + 1;
    int64_t m = mp < 10 ? mp + 3 : mp - 9;
    *year = (int)(y + (m <= 2 ? 1 : 0));
    *month = (int)m;
    *mday = (int)d;
}

static int finish_field(const txt_buf_t *o, char *buf)
{
    if (o->cut) {
        buf[0] = '\0';
        return -ENOSPC;
    }
    return (int)o->len;     /* below the buffer's size */
}

static int field_out(char *buf, size_t len, txt_buf_t *o)
{
    if (buf == NULL || len == 0u) {
        return -ENOSPC;
    }
    txt_buf_init(o, buf, len);
    return 0;
}

int nmea_fmt_lat(char *buf, size_t len, double deg)
{
    txt_buf_t o;
    if (field_out(buf, len, &o) != 0) {
        return -ENOSPC;
    }
    put_latlon(&o, deg, 2, 'N', 'S');
    return finish_field(&o, buf);
}

int nmea_fmt_lon(char *buf, size_t len, double deg)
{
    txt_buf_t o;
    if (field_out(buf, len, &o) != 0) {
        return -ENOSPC;
    }
    put_latlon(&o, deg, 3, 'E', 'W');
    return finish_field(&o, buf);
}

int nmea_fmt_fixed(char *buf, size_t len, double v, int decimals)
{
    txt_buf_t o;
    if (decimals < 0 || decimals > 6 || field_out(buf, len, &o) != 0) {
        return -ENOSPC;
    }
    put_fixed(&o, v, decimals, 1);
    return finish_field(&o, buf);
}

int nmea_fmt_angle(char *buf, size_t len, double deg)
{
    txt_buf_t o;
    if (field_out(buf, len, &o) != 0) {
        return -ENOSPC;
    }
    put_angle(&o, deg);
    return finish_field(&o, buf);
}

/* ---- sentences ---- */

const char *nmea_name(nmea_id_t id)
{
    static const char *const k_names[NMEA_COUNT] = {
        [NMEA_PASHR] = "PASHR", [NMEA_GGA] = "GGA", [NMEA_RMC] = "RMC",
        [NMEA_VTG] = "VTG",     [NMEA_ZDA] = "ZDA", [NMEA_VHW] = "VHW",
        [NMEA_HDT] = "HDT",     [NMEA_ROT] = "ROT", [NMEA_PTNTHTM] = "PTNTHTM",
    };
    return (unsigned)id < (unsigned)NMEA_COUNT ? k_names[id] : "?";
}

int nmea_plan(const nmea_sample_t *s, nmea_id_t out[NMEA_COUNT])
{
    int n = 0;
    bool att = (s->rate & NMEA_RATE_10HZ) != 0u, nav = (s->rate & NMEA_RATE_1HZ) != 0u;
    if (att) {
        out[n++] = NMEA_PASHR;
    }
    if (nav) {
        out[n++] = NMEA_GGA;
        out[n++] = NMEA_RMC;
        out[n++] = NMEA_VTG;
        out[n++] = NMEA_ZDA;
        out[n++] = NMEA_VHW;
    }
    if (att) {
        out[n++] = NMEA_HDT;
        out[n++] = NMEA_ROT;
        out[n++] = NMEA_PTNTHTM;
    }
    return n;
}

/* GGA, RMC: the position sentences. */
static void put_position(txt_buf_t *o, nmea_id_t id, const nmea_sample_t *s)
{
    int y, mo, d;
    const nmea_mode_row_t *row = nmea_mode_row(s->nav_mode);
    switch (id) {
    case NMEA_GGA:
        /* the quality from the mode table; no satellites, no HDOP, no
         * altitude (an INS at sea has none to offer) */
        txt_put_s(o, "INGGA,");
        put_time(o, s->gmt_ms);
        txt_put_c(o, ',');
        put_latlon(o, s->lat_deg, 2, 'N', 'S');
        txt_put_c(o, ',');
        put_latlon(o, s->lon_deg, 3, 'E', 'W');
        txt_put_c(o, ',');
        txt_put_c(o, row->gga_quality);
        txt_put_s(o, ",00,,,M,,M,,");
        break;
    case NMEA_RMC:
        nmea_civil_date(s->day, &y, &mo, &d);
        txt_put_s(o, "INRMC,");
        put_time(o, s->gmt_ms);
        txt_put_c(o, ',');
        txt_put_c(o, row->rmc_status);
        txt_put_c(o, ',');
        put_latlon(o, s->lat_deg, 2, 'N', 'S');
        txt_put_c(o, ',');
        put_latlon(o, s->lon_deg, 3, 'E', 'W');
        txt_put_c(o, ',');
        put_fixed(o, s->speed_kt, 2, 1);
        txt_put_c(o, ',');
        put_angle(o, s->course_deg);
        txt_put_c(o, ',');
        txt_put_u(o, (uint64_t)d, 2u);
        txt_put_u(o, (uint64_t)mo, 2u);
        const int yy = y % 100;
        txt_put_u(o, (uint64_t)yy, 2u);
        txt_put_s(o, ",,,");       /* no magnetic variation */
        txt_put_c(o, row->faa_mode);
        break;
    default:
        break;
    }
}

/* VTG, ZDA, VHW: course and speed, the date, speed through the water. */
static void put_course_time(txt_buf_t *o, nmea_id_t id, const nmea_sample_t *s)
{
    int y, mo, d;
    switch (id) {
    case NMEA_VTG:
        txt_put_s(o, "INVTG,");
        put_angle(o, s->course_deg);
        txt_put_s(o, ",T,,M,");
        put_fixed(o, s->speed_kt, 2, 1);
        txt_put_s(o, ",N,");
        put_fixed(o, s->speed_kt * KT_TO_KMH, 2, 1);
        txt_put_s(o, ",K,");
        txt_put_c(o, nmea_mode_row(s->nav_mode)->faa_mode);
        break;
    case NMEA_ZDA:
        nmea_civil_date(s->day, &y, &mo, &d);
        txt_put_s(o, "INZDA,");
        put_time(o, s->gmt_ms);
        txt_put_c(o, ',');
        txt_put_u(o, (uint64_t)d, 2u);
        txt_put_c(o, ',');
        txt_put_u(o, (uint64_t)mo, 2u);
        txt_put_c(o, ',');
        txt_put_u(o, (uint64_t)(y < 0 ? 0 : y), 4u);
        txt_put_s(o, ",00,00");    /* GMT: no local zone */
        break;
    case NMEA_VHW:
        txt_put_s(o, "INVHW,");
        put_angle(o, s->heading_deg);
        txt_put_s(o, ",T,,M,");
        put_fixed(o, s->speed_kt, 2, 1);
        txt_put_s(o, ",N,");
        put_fixed(o, s->speed_kt * KT_TO_KMH, 2, 1);
        txt_put_s(o, ",K");
        break;
    default:
        break;
    }
}

/* PASHR, HDT, ROT, PTNTHTM: heading, rate of turn, attitude. */
static void put_attitude(txt_buf_t *o, nmea_id_t id, const nmea_sample_t *s)
{
    const nmea_mode_row_t *row = nmea_mode_row(s->nav_mode);
    switch (id) {
    case NMEA_PASHR:
        /* NovAtel's form (docs/nmea-pcap.md, the navigation state):
         * time, true heading, T,
         * roll, pitch, heave (m) each with its sign, the roll, pitch and
         * heading accuracies (deg, one sigma), the GNSS quality flag and
         * the INS status flag from the mode table */
        txt_put_s(o, "PASHR,");
        put_time(o, s->gmt_ms);
        txt_put_c(o, ',');
        put_angle(o, s->heading_deg);
        txt_put_s(o, ",T,");
        put_signed(o, s->roll_deg, 2);
        txt_put_c(o, ',');
        put_signed(o, s->pitch_deg, 2);
        txt_put_c(o, ',');
        put_signed(o, s->heave_ft * FT_TO_M, 2);
        txt_put_c(o, ',');
        put_sigma(o, s->roll_sigma_deg);
        txt_put_c(o, ',');
        put_sigma(o, s->pitch_sigma_deg);
        txt_put_c(o, ',');
        put_sigma(o, s->hdg_sigma_deg);
        txt_put_c(o, ',');
        txt_put_c(o, row->pashr_gnss);
        txt_put_c(o, ',');
        txt_put_c(o, row->pashr_ins);
        break;
    case NMEA_HDT:
        txt_put_s(o, "INHDT,");
        put_angle(o, s->heading_deg);
        txt_put_s(o, ",T");
        break;
    case NMEA_ROT:
        txt_put_s(o, "INROT,");
        put_fixed(o, s->heading_rate_dps * 60.0, 2, 1);
        txt_put_c(o, ',');
        txt_put_c(o, row->rot_status);
        break;
    case NMEA_PTNTHTM:
        /* True North Technologies' HTM: true heading, status N (normal),
         * pitch, N, roll, N; dip and field strength null */
        txt_put_s(o, "PTNTHTM,");
        put_angle(o, s->heading_deg);
        txt_put_s(o, ",N,");
        put_fixed(o, s->pitch_deg, 2, 1);
        txt_put_s(o, ",N,");
        put_fixed(o, s->roll_deg, 2, 1);
        txt_put_s(o, ",N,,");
        break;
    default:
        break;
    }
}

static void put_body(txt_buf_t *o, nmea_id_t id, const nmea_sample_t *s)
{
    switch (id) {
    case NMEA_GGA:
    case NMEA_RMC:
        put_position(o, id, s);
        break;
    case NMEA_VTG:
    case NMEA_ZDA:
    case NMEA_VHW:
        put_course_time(o, id, s);
        break;
    default:
        put_attitude(o, id, s);
        break;
    }
}

int nmea_format(nmea_id_t id, const nmea_sample_t *s, char *buf, size_t len)
{
    if ((unsigned)id >= (unsigned)NMEA_COUNT || s == NULL) {
        if (buf != NULL && len > 0u) {
            buf[0] = '\0';
        }
        return -EINVAL;
    }
    char tmp[128];
    txt_buf_t o;
    txt_buf_init(&o, tmp, sizeof tmp);
    txt_put_c(&o, '$');
    put_body(&o, id, s);
    size_t body = o.len - 1u;   /* o.len: '$' and the body, 1..127 */
    uint8_t x = nmea_checksum(tmp + 1, body);
    static const char k_hex[] = "0123456789ABCDEF";
    txt_put_c(&o, '*');
    txt_put_c(&o, k_hex[x >> 4]);
    txt_put_c(&o, k_hex[x & 0xFu]);
    txt_put_c(&o, '\r');
    txt_put_c(&o, '\n');
    size_t n = o.len;
    if (o.cut || n > NMEA_MAX_CHARS || buf == NULL || n + 1u > len) {
        if (buf != NULL && len > 0u) {
            buf[0] = '\0';
        }
        return -ENOSPC;
    }
    (void)memcpy(buf, tmp, n);
    buf[n] = '\0';
    return (int)n;
}
