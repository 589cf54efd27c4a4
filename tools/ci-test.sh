#!/usr/bin/env bash
# The project's test command (README.md): the host build and all its tests,
# the same under ASan + UBSan, and the board image under QEMU. Every step
# must pass.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --workflow --preset host
cmake --workflow --preset debug
cmake --workflow --preset board
