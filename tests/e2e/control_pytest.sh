#!/usr/bin/env bash
# control_pytest.sh - the control port from a harness (docs/control.md): the
# example pytest file of tools/python (ins + ecsim through the fixture: the
# scene, a fault, the EC's NAK as an event, a lockstep scenario to an exact
# frame), its rules (tests/e2e/control_protocol_test.py) and the flood case
# (tests/e2e/control_flood_test.py: a client
# flooding garbage, one not reading, one watching: no event lost, no slip).
# Debian's pytest for /usr/bin/python3 (tools/prereq.sh: python3-pytest).
set -u
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}" "${INS_SOURCE_DIR:?}"
ECSIM_BIN="$INS_BUILD_DIR/tools/ecsim"
[ -x "$ECSIM_BIN" ] || { echo "FAIL: $ECSIM_BIN not built"; exit 1; }
/usr/bin/python3 -c 'import pytest' 2>/dev/null ||
    { echo "FAIL: pytest for /usr/bin/python3 is missing (tools/prereq.sh: python3-pytest)"; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/control_pytest.XXXXXX")
trap 'rm -rf "$work"' EXIT
export INS_BIN ECSIM_BIN
cd "$INS_SOURCE_DIR" || exit 1
# -p no:cacheprovider: nothing written into the source tree
/usr/bin/python3 -m pytest -q -p no:cacheprovider --basetemp="$work/pt" \
    tools/python tests/e2e/control_protocol_test.py tests/e2e/control_flood_test.py
rc=$?
[ $rc -eq 0 ] && echo "ok: control port (pytest)" || { echo "FAIL: pytest exit $rc"; KEEP=1; }
if [ "${KEEP:-0}" = 1 ]; then
    cp -r "$work/pt" "$INS_BUILD_DIR/control_pytest.failed" 2>/dev/null &&
        echo "(the runs' files kept in $INS_BUILD_DIR/control_pytest.failed)"
fi
exit $rc
