#!/usr/bin/env python3
"""stack_usage.py - the board image's worst-case stack, statically.

    stack_usage.py [--objdump TOOL] [--su-dir DIR]... [--verbose] ELF

Every function's frame: GCC's -fstack-usage figure (the .su files under
--su-dir, for the firmware's own code: cmake/board.cmake compiles with it),
else, for the libraries (newlib, libgcc), the sum of the stack pointer
decrements in its code (push, stmdb sp!, sub sp, str [sp, #-n]!): never
less than the truth. The call graph from the code (bl, and b to another
function: a tail call, whose callee's frame replaces the caller's in GCC's
code and adds to it in the libraries'), the indirect calls (blx) by the
rules below (an indirect call without a rule is an error). Then the deepest
chain from each context's entry:

    background   board_reset_isr (main, the background loop)
    frame        board_systick_isr (SysTick, priority 0xC0)
    console rx   board_uart0_rx_isr (0x80: preempts the frame)
    link         board_uart1_rx_isr, board_uart1_tx_isr (0x40: preempt both)

and the worst case of them nested, each exception adding the 32 bytes the
hardware stacks (plus 4 of alignment). A HardFault at that point would add
its own report's chain; it ends the program, so it is printed apart.
"""
import re
import subprocess
import sys
from collections import defaultdict

# Indirect calls (blx): the functions a call site in CALLER may reach, as a
# regex on names. Firmware: the schedule table, the timer's frame function,
# the protocol's hooks (ins.c), the console port and DX sink (drivers/board)
# and the staging callback (cmd.c). Newlib: printf's output function,
# stdio's FILE operations, exit's stream walk, raise's handler (none is
# installed: SIG_DFL, _exit).
RULES = [
    (r"^exec_frame$", r"^ins_task_\w+$"),
    (r"^board_systick_isr$", r"^run_frame$"),
    (r"^(proto_\w+|make_due.*|build_one.*|start_enabling_\w+|start_next.*|send_ef.*|send\b.*|"
     r"output_failed.*|on_rtr.*|output_done.*|start_transfer.*|start_message.*|start_input.*|"
     r"measure_expiry.*|real_time_up.*|now_us.*|on_eom.*|on_sotm.*|accept_select.*)$",
     r"^(sample_message|build_message|send_word|clock_us)$"),
    # the acceptance run's event log (proto.c tev*, and set_link which
    # inlines it): only the clock hook for its time tag
    (r"^(tev.*|set_link.*)$", r"^clock_us$"),
    # the run (src/run/run.c) and the board's platform hooks (main_board.c):
    # each call site its own hook
    (r"^(run_printf.*|param_error.*|stats_\w+|open_console.*|run_start.*)$", r"^b_print$"),
    (r"^(trace_rows.*)$", r"^b_trace$"),
    (r"^(bg_pass.*)$", r"^b_step$"),
    (r"^(run_loop.*)$", r"^(b_wait|b_step|b_trace)$"),
    (r"^(run_frames.*)$", r"^(b_open|b_close|b_stats|b_print|b_wait|b_step|b_trace)$"),
    (r"^(run_bit_stopped.*)$", r"^(b_print|b_wait|b_stats)$"),
    (r"^(run_end.*)$", r"^b_trace$"),
    (r"^(end_line.*)$", r"^uc_write_line$"),
    # the commands and what they change in the application (cmd_app_t,
    # ins.c): each handler its own operation
    (r"^(cmd_turn.*)$", r"^app_turn$"),
    (r"^(cmd_speed.*)$", r"^app_speed_change$"),
    (r"^(cmd_enter.*)$", r"^app_commit$"),
    (r"^(on_param_change.*)$", r"^app_set_course$"),
    (r"^(reset_gyro.*)$", r"^app_reset_gyro$"),
    (r"^(cmd_navsat.*)$", r"^app_navsat_fix$"),
    (r"^(cmd_emlog.*)$", r"^app_emlog$"),
    (r"^(current_value.*|cmd_show.*)$", r"^app_value$"),
    (r"^(cmd_execute.*)$", r"^app_(turn|speed_change|commit|reset_gyro|value|navsat_fix|emlog)$"),
    (r"^(con_\w+|emit.*|add_alert.*|notice.*|raise_dx_failures.*|next_alert.*|"
     r"dx_write_out.*|reply.*)$", r"^(uc_\w+|bd_\w+)$"),
    (r"^(dx_\w+)$", r"^bd_\w+$"),
    (r"^(param_commit|app_commit)$", r"^on_param_(change|reject)$"),
    (r"^(_printf_common|_printf_i|_printf_float)$", r"^(__ssputs_r|__sfputs_r)$"),
    (r"^(__sfvwrite_r|__sflush_r)$", r"^(__sread|__swrite|__sseek|__sclose)$"),
    (r"^(_fwalk|_fwalk_reent)$", r"^(_fflush_r|__sflush_r|_fclose_r|lflush)$"),
    (r"^(__sigtramp|__sigtramp_r|raise|_raise_r)$", r"^_exit$"),
    (r"^board_reset_isr$", r"^$"),      # .init_array: empty in this image
]

# Calls that cannot happen on the board, or end the program: not followed.
EXCLUDE = {
    "render": "con.c draws the screen only for a port with one (screen_mode()); the "
              "board's console port (console_board.c) is line mode",
    "__assert_func": "newlib's assertion (a failed Balloc, no heap left): it prints and "
                     "aborts; like a HardFault it ends the program",
    "cmd_script_run": "the board loads no script (no --script; cmd_init loads an empty one), "
                      "so the frame's script runner executes nothing",
}
# Calls back into a function already on the chain that do not happen:
# newlib's stdio initialization (__sinit -> __sfp -> __sinit) runs once,
# guarded by its flag. (con.c raises a DX failure's alert from a loop,
# raise_dx_failures, not by recursion.)
NO_REENTRY = {"__sinit.part.0"}
# Calls that cannot happen below another: after dx_failed the writer is no
# longer recording, so dx_record returns before formatting (dx.c).
EXCLUDE_UNDER = {("dx_failed", "dx_format"): "dx_record returns at once when the writer is "
                                             "not recording (the failure stopped it)"}

# The interrupt contexts: entry points, and what each preempts.
ISRS = [
    ("frame (SysTick, 0xC0)", ["board_systick_isr"]),
    ("console rx (UART0, 0x80)", ["board_uart0_rx_isr"]),
    ("link (UART1 rx/tx, 0x40)", ["board_uart1_rx_isr", "board_uart1_tx_isr"]),
]
# The phases of main (drivers/board/main_board.c): which of main's callees
# run in each, and which interrupts are enabled then. Start-up (start_bit,
# start): the console UART only (the frame timer and the link open in the
# run); initial BIT failed (stopped): the stopped console, no frame, no
# link; the run (run, and main's own): every interrupt.
PHASES = [
    ("start-up", r"^(start_bit|start)$", ["console rx (UART0, 0x80)"]),
    ("initial BIT failed", r"^stopped$", ["console rx (UART0, 0x80)"]),
    ("run", r"^(?!start_bit$|start$|stopped$)", [i[0] for i in ISRS]),
]
EXC_FRAME = 36          # 8 words stacked, and up to 4 bytes of alignment

FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN_RE = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
TARGET_RE = re.compile(r"^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")


def regs_in(ops):
    m = re.search(r"\{([^}]*)\}", ops)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b.strip()[1:]) - int(a.strip()[1:]) + 1 if a.strip()[1:].isdigit() else 2
        elif part:
            n += 1
    return n


def sp_decrement(mn, ops):
    """bytes this instruction takes from the stack"""
    base = mn.split(".")[0]
    if base == "push":
        return 4 * regs_in(ops)
    if base == "stmdb" and ops.startswith("sp!"):
        return 4 * regs_in(ops)
    if base in ("sub", "subw") and re.match(r"^sp,\s*(sp,\s*)?#", ops):
        return int(re.search(r"#(\d+|0x[0-9a-f]+)", ops).group(1), 0)
    if base in ("str", "strd") and re.search(r"\[sp, #-(\d+)\]!", ops):
        return int(re.search(r"\[sp, #-(\d+)\]!", ops).group(1))
    if base == "vpush":
        return 8 * regs_in(ops)
    return 0


def parse(objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    funcs = {}
    cur = None
    for line in out.splitlines():
        m = FUNC_RE.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = {"addr": int(m.group(1), 16), "frame": 0, "calls": set(),
                          "tail": set(), "indirect": 0, "dynamic": False}
            continue
        if cur is None:
            continue
        m = INSN_RE.match(line)
        if not m:
            continue
        mn, ops = m.group(2), m.group(3)
        f = funcs[cur]
        f["frame"] += sp_decrement(mn, ops)
        if re.match(r"^sub(\.w)?$", mn) and re.match(r"^sp,\s*(sp,\s*)?r", ops):
            f["dynamic"] = True
        base = mn.split(".")[0]
        if base in ("bl", "b", "blx") and not ops.startswith("r") and not ops.startswith("fp") \
                and not ops.startswith("ip") and not ops.startswith("lr"):
            t = TARGET_RE.match(ops)
            if t and t.group(3) is None and t.group(2) != cur:
                (f["calls"] if base != "b" else f["tail"]).add(t.group(2))
        elif base == "blx":
            f["indirect"] += 1
        elif base in ("bx", "mov") and base == "bx" and ops not in ("lr",):
            pass
    return funcs


def read_su(su_dirs):
    """name -> bytes from GCC's .su files (file:line:col:name<TAB>bytes<TAB>kind)"""
    su = {}
    if not su_dirs:
        return su
    for path in subprocess.run(["find"] + su_dirs + ["-name", "*.su"], check=True,
                               capture_output=True, text=True).stdout.split():
        with open(path) as fh:
            for line in fh:
                parts = line.rstrip("\n").split("\t")
                if len(parts) >= 3:
                    name = parts[0].rsplit(":", 1)[-1]
                    su[name] = max(su.get(name, 0), int(parts[1]))
    return su


def main(argv):
    objdump = "arm-none-eabi-objdump"
    su_dirs = []
    verbose = False
    elf = None
    i = 1
    while i < len(argv):
        if argv[i] == "--objdump":
            objdump = argv[i + 1]; i += 2
        elif argv[i] == "--su-dir":
            su_dirs.append(argv[i + 1]); i += 2
        elif argv[i] == "--verbose":
            verbose = True; i += 1
        else:
            elf = argv[i]; i += 1
    if elf is None:
        print(__doc__, file=sys.stderr)
        return 2
    funcs = parse(objdump, elf)
    su = read_su(su_dirs)
    names = list(funcs)
    errors = []
    frame_of = {}
    source = {}
    for n, f in funcs.items():
        base = n.split(".")[0]     # GCC's clones: foo.constprop.0, foo.part.0
        if n in su:
            frame_of[n], source[n] = su[n], "su"
        elif base in su and base != n:
            frame_of[n], source[n] = max(su[base], f["frame"]), "su/code"
        else:
            frame_of[n], source[n] = f["frame"], "code"
        if f["dynamic"]:
            errors.append(f"{n}: stack pointer moved by a register (alloca or VLA)")
    edges = defaultdict(set)
    for n, f in funcs.items():
        edges[n] |= f["calls"] | f["tail"]
        if f["indirect"]:
            for caller_re, target_re in RULES:
                if re.match(caller_re, n):
                    if target_re != "^$":
                        edges[n] |= {t for t in names if re.match(target_re, t)}
                    break
            else:
                errors.append(f"{n}: {f['indirect']} indirect call(s) without a rule")
    # deepest chain from a node (memoized DFS; recursion is an error, but
    # for the back-edges of NO_REENTRY, which are not followed)
    memo = {}
    onstack = []

    def deepest(n):
        if n in memo:
            return memo[n]
        if n in EXCLUDE or any((a, n) in EXCLUDE_UNDER for a in onstack):
            return (0, [])
        if n in onstack:
            if n not in NO_REENTRY:
                errors.append("recursion: " + " > ".join(onstack[onstack.index(n):] + [n]))
            return (0, [])
        onstack.append(n)
        # a tail call (b) of GCC's code leaves after the epilogue: the
        # callee's frame replaces the caller's; in the libraries' assembler
        # it is counted as a call
        tail_free = source.get(n) != "code"
        best = (frame_of.get(n, 0), [n])
        for t in sorted(edges.get(n, ())):
            if t not in funcs:
                continue
            d = deepest(t)
            own = 0 if (tail_free and t in funcs[n]["tail"] and t not in funcs[n]["calls"]) \
                else frame_of.get(n, 0)
            if own + d[0] > best[0]:
                best = (own + d[0], [n] + d[1])
        onstack.pop()
        r = best
        if not any(x in NO_REENTRY or any(x == a for a, _ in EXCLUDE_UNDER) for x in onstack):
            memo[n] = r        # a cut back-edge makes the result depend on the chain
        return r

    print("worst-case stack (frames: -fstack-usage for the firmware, the code's own pushes "
          "for the libraries; each interrupt adds the %d bytes the hardware stacks):" % EXC_FRAME)
    isr_depth = {}
    for label, roots in ISRS:
        best = max((deepest(r) for r in roots if r in funcs), key=lambda d: d[0], default=(0, []))
        isr_depth[label] = best[0] + EXC_FRAME
        print(f"  {label:32s} {best[0] + EXC_FRAME:5d}  " +
              " > ".join(f"{n} {frame_of[n]}" for n in best[1]))
    reset = frame_of.get("board_reset_isr", 0) + frame_of.get("main", 0)
    total = 0
    for label, callee_re, isrs in PHASES:
        best = (0, [])
        for t in sorted(edges.get("main", ())):
            if t in funcs and re.match(callee_re, t):
                d = deepest(t)
                if d[0] > best[0]:
                    best = d
        nested = sum(isr_depth[i] for i in isrs)
        phase = reset + best[0] + nested
        total = max(total, phase)
        print(f"  {label + ':':32s} {phase:5d} = background {reset + best[0]}"
              f" + interrupts {nested} ({', '.join(i.split(' (')[0] for i in isrs)})")
        print("      board_reset_isr %d > main %d > " % (frame_of.get("board_reset_isr", 0),
                                                       frame_of.get("main", 0)) +
              " > ".join(f"{n} {frame_of[n]}" for n in best[1]))
    hf = deepest("board_hardfault_isr") if "board_hardfault_isr" in funcs else (0, [])
    print(f"  a HardFault on top (it reports and exits): +{hf[0] + EXC_FRAME} bytes")
    for n, why in EXCLUDE.items():
        print(f"  not followed: {n}: {why}")
    for (a, n), why in EXCLUDE_UNDER.items():
        print(f"  not followed below {a}: {n}: {why}")
    for n in sorted(NO_REENTRY):
        print(f"  no re-entry: {n}")
    if verbose:
        for n in sorted(funcs, key=lambda k: -frame_of[k])[:25]:
            print(f"    {frame_of[n]:5d} {source[n]:7s} {n}")
    for e in errors:
        print(f"stack_usage: {e}", file=sys.stderr)
    print(f"stack_usage: worst case {total} bytes" + (", ERRORS above" if errors else ""))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
