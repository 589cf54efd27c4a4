#!/usr/bin/env python3
"""tools/code_rules.py - the structural rules of the code base (issue 10),
checked by the README's test command so that they stay true:

  1. no function over 80 lines in src/, drivers/ or bit/, nor in the
     host tools and benchmarks (tools/, bench/: tool_functions);
  2. production code outside src/app/ins.c never calls ins_state() (tests may);
  3. no src/ file (any subsystem folder) includes the header of a module whose file includes it
     back (no file-level circles between modules);
  4. both mains (drivers/*/main_*.c) are under 250 lines, and so is the
     file that holds a tool's main() (tools/*/: tool_mains);
  5. nothing in src/ include/ drivers/ bit/ tools/ docs/ README.md points
     at the specification's folder outside the repository ("shared/");
  6. error codes (`#define PREFIX_E_NAME (-N)` in headers of include/, src/,
     bit/ and drivers/):
     every value is used once, and each prefix keeps to its own thousand
     (exec -1000, param -2000, ...), so a code names its module.

Prints every violation and exits 1 if there is one, else prints a summary
and exits 0.
"""
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
FUNC_MAX = 80
MAIN_MAX = 250


def c_files(*dirs):
    for d in dirs:
        for dp, _, fn in os.walk(os.path.join(ROOT, d)):
            for f in sorted(fn):
                if f.endswith(".c"):
                    yield os.path.join(dp, f)


def rel(p):
    return os.path.relpath(p, ROOT)


def long_functions(dirs=("src", "drivers", "bit")):
    """A definition: a line at column 0 ending in ')' and a '{' line next."""
    bad = []
    for p in c_files(*dirs):
        lines = open(p, errors="replace").read().split("\n")
        i = 0
        while i < len(lines) - 1:
            if re.match(r"^[A-Za-z_].*\)\s*$", lines[i]) and lines[i + 1].startswith("{"):
                j = i + 2
                while j < len(lines) and not lines[j].startswith("}"):
                    j += 1
                n = j - i + 1
                if n > FUNC_MAX:
                    m = re.search(r"([A-Za-z_0-9]+)\s*\(", lines[i])
                    bad.append(f"{rel(p)}:{i + 1}: function {m.group(1) if m else '?'} "
                               f"has {n} lines (at most {FUNC_MAX})")
                i = j
            i += 1
    return bad


# The host tools and the benchmarks keep the product's function rule (issue
# 21): a list of their own, apart from the firmware's folders above.
TOOL_DIRS = ("tools", "bench")


def tool_functions():
    return long_functions(TOOL_DIRS)


def tool_mains():
    """The file with a tool's main() under MAIN_MAX lines, as the product's
    mains (bench/ has one file a program: the function rule only)."""
    bad = []
    for p in c_files("tools"):
        text = open(p, errors="replace").read()
        if re.search(r"^int main\(", text, re.M):
            n = len(text.rstrip("\n").split("\n"))
            if n >= MAIN_MAX:
                bad.append(f"{rel(p)}: {n} lines (under {MAIN_MAX}: the main of a tool)")
    return bad


def ins_state_calls():
    bad = []
    for p in c_files("src", "drivers", "bit", "tools", "bench"):
        if rel(p) == os.path.join("src", "app", "ins.c"):
            continue
        for k, line in enumerate(open(p, errors="replace"), 1):
            if re.search(r"\bins_state\s*\(\s*\)", line):
                bad.append(f"{rel(p)}:{k}: ins_state() outside src/app/ins.c (tests only)")
    return bad


def include_cycles():
    mods = {}
    where = {}
    for p in c_files("src"):            # every subsystem folder (os.walk)
        m = os.path.basename(p)[:-2]
        where[m] = rel(p)
        inc = set(re.findall(r'#include "([a-z_0-9]+)\.h"', open(p, errors="replace").read()))
        mods[m] = inc - {m}
    bad = []
    for a in sorted(mods):
        for b in sorted(mods[a]):
            if b in mods and a in mods[b] and a < b:
                bad.append(f"{where[a]} includes {b}.h and {where[b]} includes {a}.h")
    return bad


def long_mains():
    bad = []
    for d in ("posix", "board"):
        p = os.path.join(ROOT, "drivers", d, f"main_{d}.c")
        if os.path.exists(p):
            n = len(open(p, errors="replace").read().rstrip("\n").split("\n"))
            if n >= MAIN_MAX:
                bad.append(f"{rel(p)}: {n} lines (under {MAIN_MAX})")
    return bad


def shared_refs():
    try:
        out = subprocess.run(["git", "grep", "-n", "shared/", "--", "src", "include", "drivers",
                              "bit", "tools", "docs", "README.md"], cwd=ROOT,
                             capture_output=True, text=True, check=False).stdout
    except OSError:
        return ["git grep could not run"]
    return [f"{line}: points outside the repository" for line in out.splitlines()
            if not line.startswith("tools/code_rules.py")]


def error_codes():
    """Every PREFIX_E_* code distinct, and one thousand-range per prefix."""
    seen = {}
    ranges = {}
    bad = []
    for d in ("include", "drivers", "src", "bit"):
        for dp, _, fn in os.walk(os.path.join(ROOT, d)):
            for f in sorted(fn):
                if not f.endswith(".h"):
                    continue
                p = os.path.join(dp, f)
                for k, line in enumerate(open(p, errors="replace"), 1):
                    m = re.match(r"#define\s+(([A-Z0-9]+)_E_[A-Z0-9_]+)\s+\(?\s*(-\d+)\s*\)?", line)
                    if not m:
                        continue
                    name, prefix, val = m.group(1), m.group(2), int(m.group(3))
                    where = f"{rel(p)}:{k}"
                    if val in seen and seen[val][0] != name:
                        bad.append(f"{where}: {name} = {val}, the value of {seen[val][0]} "
                                   f"({seen[val][1]})")
                    seen.setdefault(val, (name, where))
                    rng = -((-val) // 1000)
                    ranges.setdefault(rng, set()).add(prefix)
    for rng, prefixes in sorted(ranges.items()):
        if len(prefixes) > 1:
            bad.append(f"error range {rng * 1000} shared by " + ", ".join(sorted(prefixes)))
    return bad


def main():
    checks = [("functions of at most 80 lines", long_functions),
              ("tools/ and bench/: functions of at most 80 lines", tool_functions),
              ("ins_state() only in src/app/ins.c", ins_state_calls),
              ("no include circles in src/", include_cycles),
              ("mains under 250 lines", long_mains),
              ("tools/: the file of main() under 250 lines", tool_mains),
              ("no ../shared references", shared_refs),
              ("error codes distinct, a range per module", error_codes)]
    failed = 0
    for name, fn in checks:
        bad = fn()
        print(f"code rules: {name}: {'ok' if not bad else str(len(bad)) + ' violation(s)'}")
        for b in bad:
            print(f"  {b}")
        failed += len(bad)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
