#!/usr/bin/env python3
"""Hand-made seeds for fuzz_proto (the op codes of fuzz/fuzz_proto.c).

    python3 fuzz/proto_seeds.py fuzz/corpus/proto
    python3 fuzz/proto_seeds.py --findings fuzz/corpus/proto-findings

writes one file per scenario (seed_*), each a script of operations.
"""
import os
import sys

SOM, SOTM, RTR, EOM, ACK, NAK, ATTN1, ATTN2, ATTN4 = range(9)   # EF table index


def ef(i):
    return [1, i]


def any_ef(code):
    return [2, code >> 8, code & 0xFF]


def data(w):
    return [3, w >> 8, w & 0xFF]


def bad(kind_ef, byte, w, x):
    return [4, (1 if kind_ef else 0) | (byte << 1), w >> 8, w & 0xFF, x]


def frames(n):          # 1..8
    return [5, n - 1]


def many(k):            # 8 * k frames, k in 1..64
    return [6, k - 1]


def ec_test(c=0):
    return [7, c]


def select(sel, som=True, eom=True, short=False, long_=False, bad_test=False):
    s = sel & 7
    s |= 0x08 if short else 0
    s |= 0x10 if long_ else 0
    s |= 0x20 if bad_test else 0
    s |= 0x40 if som else 0
    s |= 0x80 if eom else 0
    return [8, s]


def auto(rounds, on_rtr=0, on_ack=0):
    """rounds 1..16; on_rtr/on_ack: 0 answer, 1 answer 3 frames late, 2 NAK,
    3 let a frame pass"""
    return [9, ((rounds - 1) << 4) | (on_ack << 2) | on_rtr]


def enable(sel=None, long_=False):
    p = 0x80 if long_ else 0
    if sel is not None:
        p |= 1 | ((sel & 3) << 1)
    return [10, p]


def split(kind_ef, at, w, frames_between=0):
    b = (1 if kind_ef else 0) | ((at - 1) << 1)
    if frames_between:
        b |= 0x10 | ((frames_between - 1) << 5)
    return [11, b, w >> 8, w & 0xFF]


def link_normal():
    return [12, 0]


def link_full():
    return [12, 1]


def link_room(n):
    return [12, 2, n]


def link_absent_toggle():
    return [12, 3]


def wait_som(k=50):
    """frames until the INS opens a transfer, at most 8 * k"""
    return [16, k - 1]


def auto_long(sixteens, on_rtr=0, on_ack=0):
    return [17, ((sixteens - 1) << 4) | (on_ack << 2) | on_rtr]


def reset_gyro():
    return [13]


def burst(items):
    """items: ('ef', index) or ('data', word); at most 16"""
    out = [14, len(items) - 1]
    for kind, v in items:
        if kind == 'ef':
            out += [128 + (v - 128) % 9]    # bit 7 set, the EF table index mod 9
        else:
            out += [v >> 8 & 0x7F, v >> 8, v & 0xFF]
    return out


def garbage_then_ef(junk, i):
    return [15, (i << 3) | len(junk)] + list(junk)


def raw(bs):
    bs = list(bs)
    return [0, len(bs) - 1] + bs


TEST = [0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555]


def frame_bytes(kind_ef, w):
    b0 = 0xE5 if kind_ef else 0xD5
    b1, b2 = w >> 8, w & 0xFF
    return [b0, b1, b2, (~(b0 ^ b1 ^ b2)) & 0xFF]


SEEDS = {
    # the whole enabling written out word by word, a frame between steps
    'seed_enable_manual': ef(SOTM) + ec_test() + ef(EOM) + ef(RTR) + ef(ACK) + frames(1)
    + ef(RTR) + ef(ACK) + frames(2),
    # enabling, select attitude, periodic output acknowledged
    'seed_periodic_att': enable(1) + auto_long(8),
    # both messages: navigation every 384 frames
    'seed_periodic_nav': enable(3) + auto_long(16) + auto_long(16),
    # NAK of the SOM, the retransmission acknowledged; NAK of the EOM, the
    # retransmission acknowledged; NAK twice: dropped; twice more: DOWN
    'seed_nak_retransmit': enable(1) + wait_som() + ef(NAK) + ef(RTR) + ef(ACK)
    + wait_som() + ef(RTR) + ef(NAK) + ef(RTR) + ef(ACK)
    + wait_som() + ef(NAK) + ef(NAK) + wait_som() + ef(NAK) + ef(RTR) + ef(NAK) + frames(8),
    # no answers: T_RESP expiries, retransmissions, drops, DOWN
    'seed_timeouts': enable(1) + many(20) + enable(2) + auto(6, 3, 3) + many(8),
    # the EC's input transfer left open: ATTN1 from the INS
    'seed_input_timeout': enable(1) + ef(SOM) + data(0x0504) + many(1) + ef(SOTM) + data(0x040B)
    + frames(8),
    # invalid messages: each check of 4.3
    'seed_invalid': ef(SOTM) + ec_test(0xC5) + ef(EOM) + ef(SOTM) + data(0x040B) + ef(EOM)
    + enable(None) + select(1, short=True) + select(1, long_=True) + select(1, bad_test=True)
    + select(4) + select(1, som=False) + ef(EOM) + auto(4),
    # ATTN1, ATTN2, ATTN4, select 0 and the DISABLED state
    'seed_attn_disabled': enable(1) + auto(4) + ef(ATTN1) + auto(4) + ef(ATTN4) + ef(SOM)
    + data(0x1234) + ef(RTR) + ef(ATTN1) + frames(4) + ef(ATTN2) + enable(2) + auto(2)
    + select(0) + ef(SOM) + frames(8) + ef(SOTM) + ec_test() + ef(EOM) + auto(8),
    # enabling restarted by SOTM at every step
    'seed_sotm_restart': ef(SOTM) + ec_test() + ef(EOM) + ef(SOTM) + ec_test() + ef(EOM)
    + ef(RTR) + ef(SOTM) + ec_test() + ef(EOM) + ef(RTR) + ef(ACK) + ef(ATTN1) + enable(1)
    + auto(3) + ef(SOTM) + auto(4),
    # garbage, broken frames and split frames between good ones
    'seed_garbage': raw([0x00, 0xFF, 0xE5, 0x12]) + garbage_then_ef([0xD5, 0xE5, 0x01], SOTM)
    + ec_test() + bad(False, 3, 0x1234, 0x40) + split(True, 2, 0x0004) + auto(6)
    + bad(True, 0, 0x0003, 0x10) + split(True, 1, 0x0003, frames_between=3)
    + raw(frame_bytes(True, 0x0005)[:3]) + raw([0xE5] + frame_bytes(True, 0x0005)) + auto(8),
    # words in bursts (one handler call each), unknown EFs, stray data
    'seed_burst': burst([('ef', SOTM)] + [('data', w) for w in TEST] + [('ef', EOM), ('ef', RTR)])
    + burst([('ef', ACK)]) + frames(1) + burst([('ef', RTR), ('ef', ACK), ('ef', SOM)])
    + burst([('data', 0x0504), ('data', 0xAAAA), ('data', 0x0003), ('data', 0x5555), ('ef', EOM)])
    + any_ef(0x0103) + any_ef(0xFFFF) + data(0x7777) + auto(16),
    # the selection changed while a transfer is open and others wait; a slow
    # EC (answers 3 frames late, NAKs) so that messages wait and are replaced
    'seed_select_change': enable(3) + wait_som() + select(1) + auto(6) + select(3) + wait_som()
    + select(2) + auto(8) + reset_gyro() + select(3) + auto_long(4, 1, 1) + auto_long(2, 1, 2)
    + select(1) + auto_long(2, 1, 1),
    # attitude waiting while a slow navigation transfer is open, then a
    # selection without attitude: the waiting attitude message must not go
    'seed_deselect_waiting': enable(3) + wait_som() + frames(3) + ef(RTR) + frames(4) + ef(NAK)
    + frames(3) + ef(RTR) + frames(4) + ef(ACK) + frames(3) + ef(RTR) + frames(4) + ef(NAK)
    + frames(3) + ef(RTR) + frames(4) + select(2) + ef(ACK) + auto(8),
    # two RESET GYRO while a transfer is open: the newer time and status wins
    'seed_ts_replaced': enable(1) + wait_som() + reset_gyro() + frames(1) + reset_gyro()
    + frames(1) + ef(RTR) + ef(ACK) + auto(4),
    # a frame half written, then the peer goes away: the torn word is
    # discarded and counted
    'seed_torn_frame': enable(1) + link_room(2) + wait_som() + link_absent_toggle() + frames(8)
    + link_absent_toggle() + link_normal() + enable(1) + link_room(5) + wait_som()
    + link_absent_toggle() + auto(4) + link_normal() + enable(1) + auto(8),
    # a select input transfer open while both messages are NAKed twice (two
    # drops: DOWN): its EOM then gets NAK (the link is no longer ENABLED)
    'seed_select_after_down': enable(3) + select(1, som=True, eom=False) + wait_som()
    + ef(NAK) + ef(NAK) + ef(NAK) + ef(NAK) + ef(EOM) + frames(8),
    # RESET GYRO: one more time and status message
    'seed_reset_gyro': enable(1) + auto(4) + reset_gyro() + auto(8) + reset_gyro() + reset_gyro()
    + frames(1) + auto(8),
    # the peer full, then taking a few bytes, then absent and back
    'seed_peer': enable(1) + auto(4) + link_full() + many(4) + link_room(7) + auto(4)
    + link_normal() + auto(8) + link_absent_toggle() + many(20) + link_absent_toggle()
    + enable(1) + auto(8),
}


# Reproducers of the findings in fuzz/NOTES.md (checked by fuzz_proto built
# with -DFUZZ_PROTO_TX_LIVENESS): python3 fuzz/proto_seeds.py --findings DIR
FINDINGS = {
    # the peer is full while the INS sends its SOM, then takes bytes again:
    # the SOM stays queued until the INS queues its next word (the
    # retransmission, a T_RESP later), and after the link went DOWN the old
    # session's words wait for the next EC's first answer
    'tx-stall-after-full-peer': enable(1) + link_full() + wait_som() + link_normal() + frames(8)
    + link_full() + many(20) + link_normal() + many(4) + ef(SOTM),
}


def main():
    args = sys.argv[1:]
    table = SEEDS
    if args and args[0] == '--findings':
        table = FINDINGS
        args = args[1:]
    out = args[0] if args else 'fuzz/corpus/proto'
    os.makedirs(out, exist_ok=True)
    for name, ops in table.items():
        with open(os.path.join(out, name), 'wb') as f:
            f.write(bytes(b & 0xFF for b in ops))
    print(f'{len(table)} inputs in {out}')


if __name__ == '__main__':
    main()
