/* msg.h - the messages of interface.md 3: field encodings (3.1), the field
 * table of every message (3.2-3.5), building and decoding, fault holds.
 * One table-driven place shared by the INS, the tools and the tests.
 * No stdio, no allocation: usable in frame and handler context. */
#ifndef MSG_H
#define MSG_H

#include <stdbool.h>
#include <stdint.h>

typedef enum {
    MSG_ENC_BAM16S = 0,  /* 360/65536 deg, [-180, 180) */
    MSG_ENC_BAM16U,      /* 360/65536 deg, [0, 360) */
    MSG_ENC_RATE16,      /* 2^-10 deg/s, [-32, 32), saturating */
    MSG_ENC_VEL16,       /* 2^-7 ft/s, [-256, 256), saturating */
    MSG_ENC_BAM32S,      /* 360/2^32 deg, [-180, 180) */
    MSG_ENC_DIST32,      /* 2^-3 ft, wraps modulo 2^32 */
    MSG_ENC_SPEED16,     /* 2^-10 kt, [0, 64), saturating */
    MSG_ENC_TIME32,      /* 1 ms, [0, 86 399 999] */
    MSG_ENC_RAW16,       /* 1, [0, 65535] */
    MSG_ENC_COUNT
} msg_enc_t;

enum {
    MSG_TYPE_ATTITUDE = 0x01,
    MSG_TYPE_NAV = 0x02,
    MSG_TYPE_TIME_STATUS = 0x03,
    MSG_TYPE_TEST = 0x04,
    MSG_TYPE_SELECT = 0x05,
    MSG_TYPE_NAVSAT = 0x06,
};

#define MSG_N_ATTITUDE 14u
#define MSG_N_NAV 15u
#define MSG_N_TIME_STATUS 10u
#define MSG_N_TEST 11u
#define MSG_N_SELECT 4u
#define MSG_MAX_WORDS 32u
#define MSG_TEST_WORD_FIRST 0xAAAAu
#define MSG_TEST_WORD_LAST 0x5555u

/* select data identification bits (3.5) */
#define MSG_SEL_ATTITUDE 0x0001u
#define MSG_SEL_NAV 0x0002u
#define MSG_SEL_VALID_MASK 0x0003u

/* STATUS bits (3.6) */
#define MSG_ST_COMMS_ENABLED 0x0001u
#define MSG_ST_IBIT_PASSED 0x0002u
#define MSG_ST_RTBIT_FAIL 0x0004u
#define MSG_ST_TURN 0x0008u
#define MSG_ST_SPEED_CHANGE 0x0010u
#define MSG_ST_FAULT_ACTIVE 0x0020u
#define MSG_ST_DX_ON 0x0040u
#define MSG_ST_SEA_SHIFT 8
#define MSG_ST_SEA_MASK 0x0F00u
#define MSG_ST_RESERVED_MASK 0xF080u

/* BIT_WORD bits (3.6), 1 = failed */
#define MSG_BW_REGISTER 0x0001u
#define MSG_BW_ADDRESS 0x0002u
#define MSG_BW_ARITHMETIC 0x0004u
#define MSG_BW_CHECKSUM 0x0008u
#define MSG_BW_RTBIT 0x0010u
#define MSG_BW_IBIT_RUN 0x8000u

/* Every data field of every INS message (FAULT names of 3.2-3.4). */
typedef enum {
    MSG_F_ATT_TIME_TAG = 0,
    MSG_F_ROLL,
    MSG_F_PITCH,
    MSG_F_HEADING,
    MSG_F_ROLL_RATE,
    MSG_F_PITCH_RATE,
    MSG_F_HEADING_RATE,
    MSG_F_VEL_NORTH,
    MSG_F_VEL_EAST,
    MSG_F_VEL_VERTICAL,
    MSG_F_NAV_TIME_TAG,
    MSG_F_LATITUDE,
    MSG_F_LONGITUDE,
    MSG_F_VEL_INT_NORTH,
    MSG_F_VEL_INT_EAST,
    MSG_F_SPEED,
    MSG_F_NAV_STATUS,
    MSG_F_GMT,
    MSG_F_TGR,
    MSG_F_TS_STATUS,
    MSG_F_BIT_WORD,
    MSG_F_DATA_ID,
    MSG_F_COUNT
} msg_field_id_t;

/* The fields in the table's reading order (msg.c's k_fields, positional):
 * 16 bytes of padding each, kept for the table's legibility. */
/* NOLINTNEXTLINE(clang-analyzer-optin.performance.Padding) */
typedef struct {
    const char *name;      /* FAULT name; TIME_TAG and STATUS appear twice */
    uint8_t type;          /* message type */
    uint8_t word;          /* 1-based index of the (first) word */
    msg_enc_t enc;
    bool bit_checked;      /* runtime BIT checks it against [lo, hi] */
    double lo, hi;         /* valid range (section 6) */
    bool hi_open;          /* hi excluded */
} msg_field_t;

typedef struct {
    uint16_t w[MSG_MAX_WORDS];
    uint8_t n;
} msg_buf_t;

/* Fault holds: a held field is encoded from value instead of the live data. */
typedef struct {
    uint32_t active;                /* bit i: field i held */
    double value[MSG_F_COUNT];      /* engineering units of the encoding */
} msg_faults_t;

/* ---- encodings ---- */
/* Round to nearest (ties away from zero), wrap angles, saturate rates. */
uint32_t msg_encode(msg_enc_t enc, double value);
double msg_decode(msg_enc_t enc, uint32_t raw);
unsigned msg_enc_words(msg_enc_t enc);
/* Representable range of an encoding: value in [lo, hi] or [lo, hi).
 * (For FAULT: a value outside cannot be put in the field.) */
void msg_enc_range(msg_enc_t enc, double *lo, double *hi, bool *hi_open);
/* True if value can be held in a field of this encoding. */
bool msg_enc_representable(msg_enc_t enc, double value);

/* ---- fields ---- */
const msg_field_t *msg_field(msg_field_id_t id);
/* lo <= value < hi (or <= hi when !hi_open), f's valid range (section 6);
 * false for NaN. Compares on the bits (cheap in soft float). */
bool msg_value_in_range(const msg_field_t *f, double value);
/* All fields with this (upper-case) FAULT name: writes ids into out (up to
 * max) and returns how many (0 = unknown name). */
int msg_field_lookup(const char *name, msg_field_id_t *out, int max);
/* Word count N of a message type, 0 for an unknown type. */
unsigned msg_type_words(uint8_t type);

/* ---- building ---- */
/* values[] indexed by msg_field_id_t (engineering units; TIME32 in ms,
 * RAW16 as whole numbers); only the fields of the type are read. */
int msg_build(msg_buf_t *out, uint8_t type, const double values[MSG_F_COUNT],
              const msg_faults_t *faults);
/* The fault holds of a type's fields put into values[] (what msg_build
 * does with faults): the values then carry them (a sample, ins.c). */
void msg_apply_faults(double values[MSG_F_COUNT], uint8_t type, const msg_faults_t *faults);
void msg_build_test(msg_buf_t *out);
void msg_build_select(msg_buf_t *out, uint16_t data_id);
/* The i-th word (0-based) of the fixed test message. */
uint16_t msg_test_word(unsigned i);

/* ---- decoding and checking ---- */
/* Decode one field from a built message of its type. Returns 0 or -EINVAL. */
int msg_get_field(const msg_buf_t *m, msg_field_id_t id, double *out);
/* Header (type, count), word count, and both test words. Returns 0 or -EINVAL. */
int msg_check_frame(const msg_buf_t *m, uint8_t type);

#endif
