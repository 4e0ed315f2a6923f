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
# With the ambient cache the tiles share one -af file (a first pass fills it, each tile appends
# under its lock): not the same bytes (docs/farm.md), but the same picture within the cache's
# own noise; the file holds the first pass's records and the tiles'.
o=(-vf cornell.vf -x 64 -y 64 -ab 1 -w-)
"$q" "${o[@]}" cornell.rad >one_ab1.hdr
if "$farm" -engine parallel -tiles 2x2 -o ab1.hdr -- "${o[@]}" -af ab1.amb cornell.rad 2>ab1.err &&
	"$bin/pcompare" -m 0.01 -r 0.03 one_ab1.hdr ab1.hdr >cmp.txt; then
	ok "-ab 1, shared ambient file: within 1% in the means and 3% rrms4 of one process ($(grep rrms cmp.txt))"
else
	bad "-ab 1 with a shared ambient file: $(tail -n 2 ab1.err) $(cat cmp.txt 2>/dev/null)"
fi
grep -q "ambient first pass at 8x8 into ab1.amb" ab1.err && [ "$(stat -c %s ab1.amb)" -gt 1000 ] &&
	ok "the first pass filled the ambient file" || bad "first pass: $(head -n 2 ab1.err)"
exit $fail
