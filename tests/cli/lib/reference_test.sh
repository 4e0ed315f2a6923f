# reference_test.sh: what the tests that render the scenes of tests/data/reference share; sourced
# by tests/cli/*.sh. Sets $bin, $data and $tmp (a temporary folder, removed on exit), $fail = 0,
# and leaves the caller in tests/data/reference with RAYPATH=. so that the scenes' files resolve.
bin=${QSR_BIN:?}; data=${QSR_DATA:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$data/reference" || exit 1
export RAYPATH=.
fail=0
