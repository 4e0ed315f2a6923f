#!/bin/bash
# farm_parallel.sh: qsrfarm on GNU parallel, this host alone (--sshlogin ":", no network): the
# Cornell box in 4 and 16 tiles is the one render's bytes; a task killed mid-tile is retried
# (parallel --retries) with the same picture; the merge refuses a set with a tile missing.
. "$(dirname "$0")/lib/farm_test.sh"
command -v parallel >/dev/null || farm_skip "GNU parallel is not installed (Debian: parallel)"
farm_same parallel 2x2
farm_same parallel 4x4
farm_kill parallel
farm_interrupt parallel
farm_ambient parallel
farm_exact parallel selective
exit $fail
