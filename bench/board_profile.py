#!/usr/bin/env python3
"""board_profile.py - where the board's instructions go, by function.

Reads a QEMU log made with `-d exec,nochain,in_asm -D LOG` (see
bench/board_profile.sh): every translated block with its guest instructions
(in_asm) and every execution of a block (exec; nochain makes QEMU log each
one). Under -icount every guest instruction is the same time (shift=6:
64 ns), so instruction counts are the board's time.

Prints, per function, the instructions executed in the function itself
(self) and in it and everything it called (inclusive), with a shadow call
stack rebuilt from the blocks: a block that ends in bl/blx calls the next
one; arriving in a function already on the stack returns to it (a return,
or the end of an exception that interrupted it); a block that starts a
function without a call is an exception entry (pushed) or a tail call
(b to a function start: replaces the top).

    board_profile.py LOG [--frames N] [--top N] [--under FUNC]

--frames N divides by N (the frames of the run) to print per-frame figures;
--under FUNC counts only what runs below FUNC (e.g. exec_frame).
"""
import re
import sys
from collections import defaultdict

IN_RE = re.compile(r"^IN: (\S*)")
INSN_RE = re.compile(r"^0x([0-9a-f]+):\s+([0-9a-f]+)(?:\s+([0-9a-f]+))?\s+(\S+)\s*(.*)$")
TRACE_RE = re.compile(r"^Trace \d+: (0x[0-9a-f]+) \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] (\S*)")


def main(argv):
    path = None
    frames = 0
    top = 40
    under = None
    i = 1
    while i < len(argv):
        a = argv[i]
        if a == "--frames":
            frames = int(argv[i + 1]); i += 2
        elif a == "--top":
            top = int(argv[i + 1]); i += 2
        elif a == "--under":
            under = argv[i + 1]; i += 2
        else:
            path = a; i += 1
    if path is None:
        print(__doc__, file=sys.stderr)
        return 2

    # translated blocks: pc -> latest (ninsn, last pc, last size, last mnemonic, ops)
    latest = {}
    by_host = {}
    self_cnt = defaultdict(int)
    incl_cnt = defaultdict(int)
    calls = defaultdict(int)
    total = 0
    stack = []          # function names
    prev = None         # the previous block's info
    cur_block = None
    cur_insns = []

    def flush_block():
        nonlocal cur_block, cur_insns
        if cur_block is not None and cur_insns:
            first = cur_insns[0][0]
            last_pc, size, mnem, ops = cur_insns[-1][0], cur_insns[-1][1], cur_insns[-1][2], cur_insns[-1][3]
            latest[first] = (len(cur_insns), last_pc, size, mnem, ops)
        cur_block = None
        cur_insns = []

    with open(path, "r", errors="replace") as f:
        for line in f:
            if line.startswith("Trace "):
                flush_block()
                m = TRACE_RE.match(line)
                if not m:
                    continue
                host, pc, fn = m.group(1), int(m.group(2), 16), m.group(3) or "?"
                info = by_host.get(host)
                if info is None or info[0] != pc:
                    b = latest.get(pc)
                    if b is None:
                        continue
                    info = (pc, b)
                    by_host[host] = info
                n = info[1][0]
                # call-stack bookkeeping
                if not stack:
                    stack.append(fn)
                elif prev is not None and prev[3] in ("bl", "blx"):
                    stack.append(fn)
                    calls[fn] += 1
                elif fn != stack[-1]:
                    if fn in stack:
                        while stack[-1] != fn:
                            stack.pop()
                    elif prev is not None and prev[3].startswith("b") and not prev[3].startswith("bx") \
                            and not prev[3].startswith("bl"):
                        stack[-1] = fn          # tail call (or a branch into a local label)
                        calls[fn] += 1
                    else:
                        stack.append(fn)        # exception entry (or an unknown call)
                        calls[fn] += 1
                if under is None or under in stack:
                    total += n
                    self_cnt[fn] += n
                    for g in set(stack):
                        incl_cnt[g] += n
                prev = info[1]
                continue
            m = IN_RE.match(line)
            if m:
                flush_block()
                cur_block = m.group(1)
                continue
            if cur_block is not None:
                m = INSN_RE.match(line)
                if m:
                    pc = int(m.group(1), 16)
                    size = (len(m.group(2)) + (len(m.group(3)) if m.group(3) else 0)) // 2
                    cur_insns.append((pc, size, m.group(4).split(".")[0], m.group(5)))
    div = frames if frames > 0 else 1
    unit = "per frame" if frames > 0 else "in all"
    print(f"instructions {unit}: {total / div:.1f}" + (f" (under {under})" if under else ""))
    print(f"{'function':32s} {'self':>12s} {'inclusive':>12s} {'calls':>10s}")
    for fn, c in sorted(incl_cnt.items(), key=lambda kv: -kv[1])[:top]:
        print(f"{fn:32s} {self_cnt[fn] / div:12.1f} {c / div:12.1f} {calls[fn] / div:10.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
