#!/usr/bin/env bash
# The project's test command (README.md). Every step must pass:
#   - the prerequisites, checked first (installed if this is root or sudo
#     works without a password, else the one command that installs them);
#   - the host build and all its tests; the code's structural rules;
#   - MISRA C:2012 (cppcheck's addon) against docs/misra.md's record, and
#     clang-tidy's check set with 0 findings (tools/misra.sh, tools/tidy.sh);
#   - branch coverage of src/ and bit/ from the unit and conformance
#     suites, against docs/verification.md's thresholds;
#   - the same under ASan + UBSan (debug), and under ThreadSanitizer (tsan:
#     unit, conformance and the e2e link tests);
#   - the board image under QEMU;
#   - every fuzz target for a bounded time (FUZZ_SECONDS, default 30).
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/prereq.sh
cmake --workflow --preset host
python3 tools/code_rules.py
./tools/misra.sh
./tools/tidy.sh
cmake --workflow --preset coverage
./tools/coverage-report.sh
cmake --workflow --preset debug
cmake --workflow --preset tsan
cmake --workflow --preset board
if [ -x tools/fuzz-smoke.sh ]; then
    ./tools/fuzz-smoke.sh "${FUZZ_SECONDS:-30}"
fi
