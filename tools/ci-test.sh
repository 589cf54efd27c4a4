#!/usr/bin/env bash
# The project's test command (README.md): host build + all host tests, the
# same under ASan/UBSan. Every step must pass.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --workflow --preset host
cmake --workflow --preset debug
