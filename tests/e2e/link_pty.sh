#!/bin/bash
# e2e: the real ins and tools/ecsim over a real pty: enabling, 10 s of both
# periodic messages, periods checked, zero errors on both sides.
. "$(dirname "$0")/link_lib.bash"

attempt clean_link_case pty
finish
