#!/usr/bin/env bash
# tools/prereq.sh - what the README's commands need, checked in about a
# second; on Debian the missing packages are installed here and now when
# that can be done without asking (root, or sudo without a password), else
# the script stops at once naming the one command that installs them.
#
#   tools/prereq.sh [all]     the test command's needs (tools/ci-test.sh):
#                             the host build, the console tests (tmux), the
#                             board (arm-none-eabi-gcc, newlib, QEMU), the
#                             judges of the NMEA and link-capture tests
#                             (gpsd, gpspipe, tshark, socat), the faults
#                             of the machine (fiu-utils, libfiu-dev,
#                             faketime), the coding
#                             standard's checkers (cppcheck, clang-tidy),
#                             the run report's (matplotlib for
#                             /usr/bin/python3) and its browser (chromium)
#   tools/prereq.sh build     the run command's needs: the host build only
#   tools/prereq.sh --check [all|build]   report, install nothing
#
# Exit status: 0 everything is there (now), 1 something is missing.
set -u

check_only=0
scope=all
for a in "$@"; do
    case $a in
    --check) check_only=1 ;;
    all | build) scope=$a ;;
    -h | --help)
        sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
        exit 0
        ;;
    *)
        echo "prereq: unknown argument '$a' (all, build, --check)" >&2
        exit 2
        ;;
    esac
done

missing_pkgs=()     # Debian packages to install
missing_what=()     # what is missing, for the message

need() {            # need PACKAGE WHAT: WHAT is missing, PACKAGE provides it
    local p
    for p in "${missing_pkgs[@]}"; do
        [ "$p" = "$1" ] && return
    done
    missing_pkgs+=("$1")
    missing_what+=("$2")
}

prog() {            # prog COMMAND PACKAGE
    command -v "$1" >/dev/null 2>&1 || need "$2" "$1"
}

check() {
    missing_pkgs=()
    missing_what=()
    # ---- the host build (the run command needs these) ----
    prog cmake cmake
    if command -v cmake >/dev/null 2>&1; then
        local v
        v=$(cmake --version 2>/dev/null | sed -n '1s/.* \([0-9][0-9]*\.[0-9][0-9]*\).*/\1/p')
        if ! awk -v v="${v:-0}" 'BEGIN { split(v, a, "."); exit !(a[1] > 3 || (a[1] == 3 && a[2] >= 25)) }'; then
            need cmake "cmake >= 3.25 (found ${v:-?})"
        fi
    fi
    prog gcc gcc
    prog make make
    # the curses console: its header (find_package(Curses))
    if [ ! -e /usr/include/curses.h ] && [ ! -e /usr/include/ncurses.h ]; then
        need libncurses-dev "curses.h"
    fi
    [ "$scope" = build ] && return
    # ---- the test command ----
    prog tmux tmux                              # the curses console in tmux (e2e)
    prog arm-none-eabi-gcc gcc-arm-none-eabi    # the board image
    if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
        local libc
        libc=$(arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb -print-file-name=libc.a 2>/dev/null)
        [ -n "$libc" ] && [ "$libc" != libc.a ] && [ -e "$libc" ] ||
            need libnewlib-arm-none-eabi "newlib for arm-none-eabi"
    fi
    prog qemu-system-arm qemu-system-arm        # the board tests
    prog gpsd gpsd                              # the NMEA judge
    prog gpspipe gpsd-clients
    prog socat socat                            # the NMEA test's UDP listener
    prog tshark tshark                          # the link-capture judge
    prog xmllint libxml2-utils                  # the JUnit report against the Ant schema
    prog python3 python3                        # stopped-terminal and bell cases (pty)
    prog unshare util-linux                     # a real full disk (private tmpfs)
    # the faults of the machine (tests/e2e/fault_*.sh, docs/reliability.md)
    prog fiu-run fiu-utils                      # libfiu's POSIX wrappers (fiu_posix_preload.so)
    [ -e /usr/include/fiu-control.h ] || need libfiu-dev "fiu-control.h (the fault shim)"
    prog faketime faketime                      # libfaketime: the real-time clock stepped
    prog clang clang                            # the fuzzers (libFuzzer)
    prog gcovr gcovr                            # the coverage report (tools/coverage-report.sh)
    prog cppcheck cppcheck                      # MISRA C:2012 (tools/misra.sh)
    prog clang-tidy clang-tidy                  # tools/tidy.sh
    # tools/ins-report: Debian's matplotlib is for Debian's python3 (a
    # python3 earlier in PATH, pyenv or a venv, may not have it)
    /usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1 ||
        need python3-matplotlib "matplotlib for /usr/bin/python3 (tools/ins-report)"
    # the control port's harness example and flood case (tests/e2e/control_pytest.sh)
    /usr/bin/python3 -c 'import pytest' >/dev/null 2>&1 ||
        need python3-pytest "pytest for /usr/bin/python3 (tools/python, e2e.control_pytest)"
    prog chromium chromium                      # the report in a browser (e2e)
    if command -v clang >/dev/null 2>&1; then
        local fz
        fz=$(clang -print-file-name=libclang_rt.fuzzer-x86_64.a 2>/dev/null)
        [ -n "$fz" ] && [ -e "$fz" ] || case $(uname -m) in
            x86_64) need libclang-rt-14-dev "libFuzzer's runtime for clang" ;;
        esac
    fi
}

check
[ ${#missing_pkgs[@]} -eq 0 ] && exit 0

echo "prereq: missing: ${missing_what[*]}"
if ! command -v apt-get >/dev/null 2>&1 || ! command -v dpkg >/dev/null 2>&1; then
    echo "prereq: this is not a Debian system: install the programs above" \
         "(Debian packages: ${missing_pkgs[*]}) and run the command again" >&2
    exit 1
fi
cmd="apt-get update && apt-get install -y --no-install-recommends ${missing_pkgs[*]}"
if [ "$check_only" -eq 1 ]; then
    echo "prereq: install them with: sudo sh -c '$cmd'" >&2
    exit 1
fi
if [ "$(id -u)" -eq 0 ]; then
    run=(sh -c)
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    run=(sudo sh -c)
else
    echo "prereq: install them with: sudo sh -c '$cmd'" >&2
    exit 1
fi
echo "prereq: installing ${missing_pkgs[*]}"
# no questions (tshark asks whether non-root users may capture: no)
if ! "${run[@]}" "export DEBIAN_FRONTEND=noninteractive; $cmd" >/tmp/prereq-apt.$$.log 2>&1; then
    tail -20 /tmp/prereq-apt.$$.log >&2
    echo "prereq: the installation failed (log: /tmp/prereq-apt.$$.log)" >&2
    exit 1
fi
rm -f /tmp/prereq-apt.$$.log
check
if [ ${#missing_pkgs[@]} -ne 0 ]; then
    echo "prereq: still missing after the installation: ${missing_what[*]}" >&2
    exit 1
fi
echo "prereq: all there"
exit 0
