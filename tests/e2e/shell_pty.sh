#!/bin/bash
# shell_pty - ins in an interactive shell, as a newcomer types it: through a
# pseudo-terminal, bash -i with job control runs `ins ... &` (the README's
# pattern) and `setsid -w ins ...` (no controlling terminal). ins must take
# the line console and say so once on stderr, never be stopped by the
# terminal ("Stopped" / SIGTTOU / SIGTTIN, also with `stty tostop`), and end
# with exit status 0.
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v python3 >/dev/null || { echo "SKIP: no python3"; exit 0; }
cat >"$tmp/drive.py" <<'PY'
import os, pty, sys, time, select
cmds = sys.argv[1:]
pid, fd = pty.fork()
if pid == 0:
    os.environ["PS1"] = "$ "
    os.execvp("bash", ["bash", "--norc", "--noprofile", "-i"])
out = b""
def until(marker, limit):
    global out
    end = time.time() + limit
    while marker not in out and time.time() < end:
        r, _, _ = select.select([fd], [], [], 0.2)
        if r:
            try:
                out += os.read(fd, 4096)
            except OSError:
                break
    return marker in out
for i, c in enumerate(cmds):
    # the marker split in the typed line: the terminal's echo of it differs
    sep = " " if c.rstrip().endswith("&") else "; "     # "cmd &; x" is a syntax error
    os.write(fd, (c + sep + "echo D''ONE%d\n" % i).encode())
    if not until(b"DONE%d\r\n" % i, 60):
        break
os.write(fd, b"exit\n")
until(b"\xff", 2)
sys.stdout.write(out.decode("utf-8", "replace").replace("\r", ""))
PY
python3 "$tmp/drive.py" \
    "cd $tmp" \
    "$INS_BIN --duration 2 2>bg.err & sleep 0.5; jobs -l" \
    "wait %1; echo bg_rc=\$?" \
    "setsid -w $INS_BIN --duration 1 --quiet 2>ns.err; echo ns_rc=\$?" \
    "stty tostop; $INS_BIN --duration 1 2>ts.err & sleep 0.3; wait %1; echo ts_rc=\$?; stty -tostop" \
    >"$tmp/session" 2>&1
grep -q 'Stopped' "$tmp/session" && { cat "$tmp/session"; fail "the shell stopped ins"; }
grep -q 'bg_rc=0$' "$tmp/session" || { cat "$tmp/session" "$tmp/bg.err"; fail "background run"; }
# with tostop a background write would stop the job: SIGTTOU is ignored
grep -q 'ts_rc=0$' "$tmp/session" || { cat "$tmp/session" "$tmp/ts.err"; fail "tostop run"; }
grep -q 'ns_rc=0$' "$tmp/session" || { cat "$tmp/session" "$tmp/ns.err"; fail "setsid run"; }
n=$(grep -c "ins: not the terminal's foreground job: the line console (as --headless)" "$tmp/bg.err")
(( n == 1 )) || { cat "$tmp/bg.err"; fail "background: said $n times, want once"; }
grep -q 'ins: no controlling terminal: the line console (as --headless)' "$tmp/ns.err" \
    || { cat "$tmp/ns.err"; fail "setsid: not said"; }
# the line console's end line, on the terminal
grep -q 't=2\.00 .*(end)$' "$tmp/session" || { cat "$tmp/session"; fail "background: no end line"; }

# the README's Wireshark block as written (build/host/ and /tmp/ins.pty moved
# into this build and this directory; the GUI line left out), typed into
# the interactive shell: ins in the background, ecsim, wait
: "${INS_SOURCE_DIR:?}" "${INS_BUILD_DIR:?}"
awk '/^### The link in Wireshark/ { s = 1; next } s && /^    / { print substr($0, 5); b = 1; next }
     s && b { exit }' "$INS_SOURCE_DIR/README.md" >"$tmp/block"
grep -q ' &' "$tmp/block" && grep -q 'ecsim' "$tmp/block" || { cat "$tmp/block"; fail "README block not found"; }
args=("cd $tmp")
while IFS= read -r line; do
    line=${line%%#*}                               # the comments
    [[ $line =~ ^[[:space:]]*wireshark ]] && continue
    [[ $line =~ [^[:space:]] ]] || continue
    line=${line//build\/host\//$INS_BUILD_DIR/}
    line=${line//\/tmp\/ins.pty/$tmp/ins.pty}
    args+=("$line")
done <"$tmp/block"
args+=("echo readme_rc=\$?; ls -l ins.pcapng")
python3 "$tmp/drive.py" "${args[@]}" >"$tmp/readme" 2>&1
grep -q 'Stopped' "$tmp/readme" && { cat "$tmp/readme"; fail "README block: the shell stopped a job"; }
grep -q '^ecsim: ok' "$tmp/readme" || { cat "$tmp/readme"; fail "README block: ecsim not ok"; }
grep -q 'readme_rc=0' "$tmp/readme" || { cat "$tmp/readme"; fail "README block: ins exit status"; }
[[ -s $tmp/ins.pcapng ]] || fail "README block: no capture"
echo "PASS shell_pty"
