#!/bin/bash
# farm_slurm.sh: qsrfarm on a single-node Slurm cluster this test starts for itself (munge key,
# slurm.conf, munged, slurmctld and slurmd in its temporary folder, every daemon on 127.0.0.1
# alone; all stopped at the end, also when a check fails): the Cornell box in 4 and 16 tiles is
# the one render's bytes; a task killed mid-tile is run again (qsrfarm resubmits the failed
# tasks) with the same picture; the merge refuses a set with a tile missing. Skipped, saying so,
# where Slurm or munge is not installed, or not run as root (slurmd starts tasks as their user).
lib=$(cd "$(dirname "$0")/lib" && pwd)
. "$lib/farm_test.sh"
. "$lib/slurm_cluster.sh"
missing=$(PATH=$PATH:/usr/sbin slurm_missing)
[ -z "$missing" ] || farm_skip "not installed: $missing (Debian: slurm-wlm munge)"
[ "$(id -u)" -eq 0 ] || farm_skip "a Slurm cluster of the test's own needs root (slurmd runs the tasks as their user)"
trap 'slurm_stop; rm -rf "$tmp"' EXIT
slurm_start "$tmp/slurm" || { echo "FAIL the test's Slurm cluster did not start"; exit 1; }
ok "a single-node Slurm cluster on 127.0.0.1 is up"
farm_same slurm 2x2
farm_same slurm 4x4
farm_kill slurm
farm_interrupt slurm
farm_ambient slurm
farm_exact slurm
grep -q "^qsrfarm: retrying tiles 1 " kill_slurm.err && ok "slurm: tile 1 resubmitted" || bad "slurm: no retry of tile 1: $(cat kill_slurm.err)"
slurm_stop
exit $fail
