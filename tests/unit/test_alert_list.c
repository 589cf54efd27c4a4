/* test_alert_list - the prioritized alert list (spec 3.4, operator.md 3):
 * priority order of Table 2 with the four protocol alerts, FIFO among
 * equals, time of receipt kept, at least 50 entries, replacement of the
 * lowest priority when full (or drop, counted); and on the console: shown
 * at once when none is displayed, else the pending count; ESC shows the
 * next and removes the one displayed; DX ALERT / ALERT_REMOVED records; the
 * bell for two seconds, about four a second. */
#include <string.h>

#include "alert.h"
#include "con_testkit.h"
#include "simtime.h"

static alert_t mk(alert_id_t id, uint32_t gmt)
{
    alert_t a;
    memset(&a, 0, sizeof a);
    a.id = id;
    a.gmt_ms = gmt;
    a.frame = gmt;
    return a;
}

static void test_priority_table(void)
{
    /* Table 2 order with interface.md 5's four after "Invalid Test Pattern" */
    CHECK_STR(alert_text(ALERT_RUNTIME_BIT_FAILURE), "Runtime Bit Failure");
    CHECK(ALERT_INVALID_TEST_PATTERN < ALERT_EC_RESPONSE_TIMEOUT);
    CHECK(ALERT_RETRANSMISSION_FAILED < ALERT_EC_COMMS_UP);
    CHECK_STR(alert_text(ALERT_INVALID_ENTRY), "Invalid Entry");
    CHECK_EQ(ALERT_COUNT, 32);
    for (int i = 0; i < ALERT_COUNT; i++) {
        CHECK_EQ(alert_lookup(alert_text((alert_id_t)i)), i);
    }
}

/* The whole of Table 2 (operator.md 3) with interface.md 5's four after
 * "Invalid Test Pattern Received", by text, in decreasing priority: the
 * enum order is the priority, so pin every position, and check that the
 * list really displays them in this order whatever the arrival order. */
static const char *const k_table2[] = {
    "Runtime Bit Failure",
    "Initial Bit Register Test Failure",
    "Initial Bit Address Read/Write Failure",
    "Initial Bit Arithmetic Test Failure",
    "Initial Bit Memory Checksum Failure",
    "Initial Bit Test Successful",
    "Fault Changes Completed",
    "Invalid Message Type in Message",
    "Invalid Number of Words in Message",
    "Invalid Test Pattern Received",
    "EC Response Timeout",
    "ATTN1 Received from EC",
    "NAK Received from EC",
    "Message Retransmission Failed",
    "EC Communications Up",
    "EC Communications Down",
    "EC Communications Enabled",
    "Select Message Received from EC",
    "Invalid Course Change",
    "Invalid Speed Change",
    "Invalid Turn Command",
    "Invalid DX File Specified",
    "Unable To Open DX File",
    "DX Disk File Write Error",
    "Parameter Initialization Complete",
    "Parameter Changes Completed",
    "Invalid Set Parameter Change Request",
    "Invalid Show Parameter Request",
    "Invalid Fault Request",
    "Invalid Data Extract Request",
    "Invalid Enter Command",
    "Invalid Entry",
};

static void test_table2_full_order(void)
{
    CHECK_EQ(sizeof k_table2 / sizeof k_table2[0], (size_t)ALERT_COUNT);
    for (int i = 0; i < ALERT_COUNT; i++) {
        CHECK_STR(alert_text((alert_id_t)i), k_table2[i]);
    }
    /* arrival in reverse priority order, the first one displayed at once;
     * the pending ones come out by priority */
    alert_list_t l;
    alert_list_init(&l, 50);
    alert_t first = mk(ALERT_INVALID_ENTRY, 0);
    CHECK_EQ(alert_list_add(&l, &first, NULL), ALERT_ADDED);
    for (int i = ALERT_COUNT - 1; i >= 0; i--) {
        alert_t a = mk((alert_id_t)i, (uint32_t)(100 - i));
        CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    }
    CHECK_EQ(alert_list_pending(&l), (uint32_t)ALERT_COUNT);
    for (int i = 0; i < ALERT_COUNT; i++) {
        alert_t removed;
        CHECK_EQ(alert_list_next(&l, &removed), 1);
        const alert_t *d = alert_list_displayed(&l);
        CHECK(d != NULL);
        if (d != NULL) {
            CHECK_STR(alert_text(d->id), k_table2[i]);
        }
    }
}

static void test_order(void)
{
    alert_list_t l;
    alert_list_init(&l, 50);
    alert_t a = mk(ALERT_INVALID_ENTRY, 1);
    CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    CHECK(alert_list_displayed(&l) != NULL);
    CHECK_EQ(alert_list_displayed(&l)->id, ALERT_INVALID_ENTRY);  /* at once */
    CHECK_EQ(alert_list_pending(&l), 0);
    /* a higher one does not take the display: it is pending */
    alert_t b[] = {mk(ALERT_INVALID_SET, 2), mk(ALERT_RUNTIME_BIT_FAILURE, 3),
                   mk(ALERT_INVALID_SET, 4), mk(ALERT_EC_COMMS_UP, 5),
                   mk(ALERT_INVALID_ENTRY, 6)};
    for (size_t i = 0; i < sizeof b / sizeof b[0]; i++) {
        CHECK_EQ(alert_list_add(&l, &b[i], NULL), ALERT_ADDED);
    }
    CHECK_EQ(alert_list_displayed(&l)->id, ALERT_INVALID_ENTRY);
    CHECK_EQ(alert_list_pending(&l), 5);
    /* display order: priority, then arrival */
    uint32_t want_gmt[] = {3, 5, 2, 4, 6};
    for (uint32_t k = 0; k < 5; k++) {
        const alert_t *p = alert_list_peek(&l, k);
        CHECK(p != NULL);
        if (p != NULL) {
            CHECK_EQ(p->gmt_ms, want_gmt[k]);
        }
    }
    CHECK(alert_list_peek(&l, 5) == NULL);
    /* ESC: the displayed one goes, the best pending shows, time kept */
    alert_t removed;
    for (uint32_t k = 0; k < 5; k++) {
        CHECK_EQ(alert_list_next(&l, &removed), 1);
        CHECK_EQ(alert_list_displayed(&l)->gmt_ms, want_gmt[k]);
        CHECK_EQ(alert_list_pending(&l), 4 - k);
    }
    CHECK_EQ(removed.gmt_ms, 4);
    CHECK_EQ(alert_list_next(&l, &removed), 1);
    CHECK(alert_list_displayed(&l) == NULL);
    CHECK_EQ(alert_list_next(&l, &removed), 0);
}

static void test_limit_and_replacement(void)
{
    alert_list_t l;
    alert_list_init(&l, 10);           /* clamped to the minimum of 50 */
    CHECK_EQ(l.cap, ALERT_LIST_MIN);
    /* 50 alerts fit: one displayed and 49 pending */
    for (uint32_t i = 0; i < 50; i++) {
        alert_t a = mk(i < 10 ? ALERT_INVALID_SET : ALERT_INVALID_ENTRY, 100 + i);
        CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    }
    CHECK_EQ(alert_list_pending(&l), 49);
    /* full: an equal one is dropped and counted */
    alert_t same = mk(ALERT_INVALID_ENTRY, 999);
    alert_t removed;
    CHECK_EQ(alert_list_add(&l, &same, &removed), ALERT_DROPPED);
    CHECK_EQ(l.dropped, 1);
    CHECK_EQ(alert_list_pending(&l), 49);
    /* a higher one replaces the lowest priority (of those, the newest) */
    alert_t hi = mk(ALERT_EC_COMMS_DOWN, 1000);
    CHECK_EQ(alert_list_add(&l, &hi, &removed), ALERT_REPLACED);
    CHECK_EQ(removed.id, ALERT_INVALID_ENTRY);
    CHECK_EQ(removed.gmt_ms, 149);
    CHECK_EQ(alert_list_pending(&l), 49);
    CHECK_EQ(alert_list_peek(&l, 0)->id, ALERT_EC_COMMS_DOWN);
    /* keep replacing until only higher ones are left */
    for (uint32_t i = 0; i < 60; i++) {
        alert_t h = mk(ALERT_INVALID_SET, 2000 + i);
        int r = alert_list_add(&l, &h, &removed);
        CHECK(r == ALERT_REPLACED || r == ALERT_DROPPED);
    }
    for (uint32_t k = 0; k < alert_list_pending(&l); k++) {
        CHECK(alert_list_peek(&l, k)->id <= ALERT_INVALID_SET);
    }
    CHECK_EQ(alert_list_peek(&l, 0)->id, ALERT_EC_COMMS_DOWN);
    /* among the INVALID_SET ones the oldest survive (FIFO kept) */
    CHECK_EQ(alert_list_peek(&l, 1)->gmt_ms, 101);
}

/* On the console: display, pending count, ESC, DX records, the bell. */
static void test_console(void)
{
    kit_boot(&kit_screen_port, 0);
    kit_run(5);
    /* "Parameter Initialization Complete" is shown at once */
    const alert_t *d = alert_list_displayed(con_alerts(&kit_con));
    CHECK(d != NULL && d->id == ALERT_PARAM_INIT_COMPLETE);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "Parameter Initialization Complete") != NULL);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "0 PENDING") != NULL);
    /* DX on: from now on alerts are recorded */
    CHECK_EQ(ins_submit_line("DX ON alerts.csv"), 0);
    kit_run(5);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
    /* three alerts: the displayed one stays, the count rises */
    CHECK_EQ(ins_submit_line("BOGUS ONE"), 0);
    CHECK_EQ(ins_submit_line("SHOW NOTHING"), 0);
    CHECK_EQ(ins_submit_line("ENTER"), 0);
    int bells0 = kit_bells;
    uint64_t t0 = kit_now_ns;
    kit_run(3);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "Parameter Initialization Complete") != NULL);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "3 PENDING") != NULL);
    /* the bell: two seconds from the last new alert, about four a second */
    kit_run(1200);    /* 3 s */
    int rung = kit_bells - bells0;
    CHECK(rung >= 7 && rung <= 9);
    CHECK(kit_now_ns - t0 > 2000000000ull);
    int after = kit_bells;
    kit_run(400);
    CHECK_EQ(kit_bells, after);      /* quiet after two seconds */
    /* ESC: the next pending by priority: Invalid Show, Invalid Enter, Invalid Entry */
    kit_key(CON_KEY_ESC);
    kit_run(1);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "Invalid Show Parameter Request") != NULL);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "2 PENDING") != NULL);
    CHECK(strstr(kit_drawn.row[CON_ALERT_DETAIL_ROW], "NOTHING") != NULL);
    kit_key(CON_KEY_ESC);
    kit_run(1);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "Invalid Enter Command") != NULL);
    kit_key(CON_KEY_ESC);
    kit_key(CON_KEY_ESC);
    kit_run(1);
    CHECK(strstr(kit_drawn.row[CON_ALERT_ROW], "no alert") != NULL);
    kit_key(CON_KEY_ESC);           /* nothing displayed: nothing happens */
    kit_run(1);
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    kit_run(2);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_OFF);
    CHECK_EQ(kit_dx_count("ALERT", "Invalid Entry"), 1);
    CHECK_EQ(kit_dx_count("ALERT", "Invalid Show Parameter Request"), 1);
    CHECK_EQ(kit_dx_count("ALERT", "Invalid Enter Command"), 1);
    CHECK_EQ(kit_dx_count("ALERT_REMOVED", NULL), 4);
    CHECK_EQ(kit_dx_count("ALERT_REMOVED", "Parameter Initialization Complete"), 1);
    con_close(&kit_con);
}

/* Replacement on the console writes ALERT_REMOVED at the new alert's time. */
static void test_console_replacement(void)
{
    kit_boot(&kit_lines_port, 0);
    CHECK_EQ(ins_submit_line("DX ON repl.csv"), 0);
    kit_run(2);
    /* 49 more Invalid Entry: 50 in the list with the init alert */
    for (int i = 0; i < 49; i++) {
        CHECK_EQ(ins_submit_line("X"), 0);
        kit_run(1);
    }
    CHECK_EQ(alert_list_pending(con_alerts(&kit_con)), 49);
    CHECK_EQ(ins_submit_line("Y"), 0);          /* equal priority: dropped */
    kit_run(1);
    CHECK_EQ(con_alerts(&kit_con)->dropped, 1);
    CHECK_EQ(ins_submit_line("ENTER"), 0);      /* higher: replaces one */
    uint64_t f = kit_frame;
    kit_run(1);
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    kit_run(2);
    CHECK_EQ(kit_dx_count("ALERT", "Invalid Entry"), 50);
    CHECK_EQ(kit_dx_count("ALERT", "Invalid Enter Command"), 1);
    CHECK_EQ(kit_dx_count("ALERT_REMOVED", "Invalid Entry"), 1);
    /* the dropped one is recorded as raised, marked as not listed */
    CHECK(strstr(kit_file, "[not listed: list full]") != NULL);
    /* its time: the frame of the ENTER */
    char want[64];
    uint64_t t_ms = (simtime_us(f) + 500) / 1000;
    snprintf(want, sizeof want, ",%llu.%03u,ALERT_REMOVED,Invalid Entry,",
             (unsigned long long)(t_ms / 1000), (unsigned)(t_ms % 1000));
    CHECK(strstr(kit_file, want) != NULL);
    /* lines mode printed every alert */
    CHECK(kit_find_line("ALERT Invalid Enter Command", "nothing staged") >= 0);
    con_close(&kit_con);
}

int main(void)
{
    test_priority_table();
    test_table2_full_order();
    test_order();
    test_limit_and_replacement();
    test_console();
    test_console_replacement();
    return tcheck_done();
}
