/* tl_text.c - message tags and field values as the tools print them
 * (toollib.h). */
#include <stdio.h>

#include "toollib.h"

const char *tl_msg_tag(uint8_t type)
{
    switch (type) {
    case MSG_TYPE_ATTITUDE: return "ATT";
    case MSG_TYPE_NAV: return "NAV";
    case MSG_TYPE_TIME_STATUS: return "TS";
    case MSG_TYPE_TEST: return "TEST";
    case MSG_TYPE_SELECT: return "SELECT";
    case MSG_TYPE_NAVSAT: return "NAVSAT";
    default: return "type?";
    }
}

int tl_fmt_field(char *out, size_t len, msg_enc_t enc, double v)
{
    switch (enc) {
    case MSG_ENC_TIME32: {
        uint32_t ms = (uint32_t)v;
        return snprintf(out, len, "%02u:%02u:%02u.%03u", ms / 3600000u, ms / 60000u % 60u,
                        ms / 1000u % 60u, ms % 1000u);
    }
    case MSG_ENC_RAW16: return snprintf(out, len, "0x%04X", (unsigned)v);
    case MSG_ENC_BAM32S: return snprintf(out, len, "%.7f", v);
    case MSG_ENC_DIST32: return snprintf(out, len, "%.3f", v);
    default: return snprintf(out, len, "%.4f", v);
    }
}
