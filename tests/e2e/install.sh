#!/bin/bash
# install - what a Linux user gets (issue 26): `cmake --install` into a
# DESTDIR puts the programs, man pages, bash completion, the Wireshark
# dissector, the docs and the control port's Python client (share/ins/python)
# in their places, insctl imports from there, and the installed programs run
# (ins --version, a short ins run with initial BIT, ecsim --help, insmon
# --version); `cpack -G DEB` makes a package whose files (dpkg -x) run the
# same way and whose control names its dependencies.
# It installs what was built, so it needs the tools too (cmake/ins_groups.cmake
# reads these): $INS_BUILD_DIR/tools/ecsim $INS_BUILD_DIR/tools/insmon
set -euo pipefail
: "${INS_BUILD_DIR:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
check_tree() { # root of an installed /usr
    local u=$1 what=$2 f
    for f in bin/ins bin/ecsim bin/insmon share/man/man1/ins.1 share/man/man1/ecsim.1 \
             share/man/man1/insmon.1 share/bash-completion/completions/ins \
             share/bash-completion/completions/ecsim share/bash-completion/completions/insmon \
             share/doc/ins-sim/README.md share/doc/ins-sim/console.md \
             share/ins/python/insctl.py share/ins/python/conftest.py \
             share/ins/python/test_example.py; do
        [[ -e $u/$f ]] || fail "$what: no $f"
    done
    [[ -n $(find "$u/lib" -path '*/wireshark/plugins/inslink.lua') ]] \
        || fail "$what: no Wireshark dissector"
    # the control port's Python client imports from where it is installed
    python3 -B -c "import sys; sys.path.insert(0, sys.argv[1]); import insctl; insctl.Client" \
        "$u/share/ins/python" || fail "$what: import insctl from share/ins/python"
    "$u/bin/ins" --version | grep -Eq '^ins [0-9a-zA-Z._+-]+$' || fail "$what: ins --version"
    # initial BIT checks the installed program's own bytes: they are unchanged
    (cd "$tmp" && "$u/bin/ins" --headless --virtual-time --duration 1 --quiet \
        </dev/null >"$tmp/run.out" 2>&1) || { cat "$tmp/run.out"; fail "$what: ins run"; }
    grep -q 'Initial Bit Test Successful' "$tmp/run.out" || fail "$what: no BIT success"
    "$u/bin/ecsim" --help | grep -q '^usage: ecsim ' || fail "$what: ecsim --help"
    "$u/bin/insmon" --version | grep -q '^insmon ' || fail "$what: insmon --version"
    if command -v groff >/dev/null; then
        for f in "$u"/share/man/man1/*.1; do
            groff -man -ww -z "$f" 2>"$tmp/groff" && [[ ! -s $tmp/groff ]] \
                || { cat "$tmp/groff"; fail "$what: $f: groff warnings"; }
        done
    fi
    bash -c "source '$u/share/bash-completion/completions/ins'; COMP_WORDS=(ins --scr);
             COMP_CWORD=1; _ins_sim_complete; echo \"\${COMPREPLY[*]}\"" >"$tmp/comp"
    grep -qx -- '--script --script-lenient' "$tmp/comp" || { cat "$tmp/comp"; fail "$what: completion"; }
}
DESTDIR="$tmp/dest" cmake --install "$INS_BUILD_DIR" --prefix /usr >"$tmp/install.log" \
    || { cat "$tmp/install.log"; fail "cmake --install"; }
check_tree "$tmp/dest/usr" "cmake --install"
echo "ok: cmake --install"
if command -v dpkg-deb >/dev/null; then
    cpack --config "$INS_BUILD_DIR/CPackConfig.cmake" -G DEB -B "$tmp/pkg" >"$tmp/cpack.log" \
        || { cat "$tmp/cpack.log"; fail "cpack -G DEB"; }
    deb=$(ls "$tmp"/pkg/*.deb)
    dpkg-deb -f "$deb" Package | grep -qx ins-sim || fail "deb: package name"
    dpkg-deb -f "$deb" Depends | grep -q 'libc6' || fail "deb: no Depends"
    dpkg -x "$deb" "$tmp/x"
    check_tree "$tmp/x/usr" "deb"
    echo "ok: cpack -G DEB ($(basename "$deb"))"
else
    echo "SKIP: the .deb (no dpkg-deb)"
fi
echo "PASS install"
