# snapshot_test.sh: what the snapshot command-line tests share; sourced by tests/cli/snapshot_*.sh.
# The qsrpict tests' setup (lib/qsrpict_test.sh: a fresh temporary folder holding the reference
# Cornell box, ok/bad and $fail), and $s, the snapshot under test.
. "$(dirname "${BASH_SOURCE[0]}")/qsrpict_test.sh"
s="$bin/snapshot"
