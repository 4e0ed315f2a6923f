#!/bin/bash
# selective_refine.sh: qsrpict -Ed (quadtree leaves split where their sample differs from a
# neighbour's): on a guide that misses everything, refinement adds samples where the picture
# changes, keeps every unrefined sample, lowers the reconstruction error, counts its samples
# truly in the header, gives the same picture for every thread count, and refuses bad uses.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
pgm 128 128 0 > zero.pgm
V="-vf cornell.vf -x 128 -y 128 -pj 0 -w-"

"$q" $V -ps 1 cornell.rad > ref.hdr
"$q" $V -E zero.pgm -Ep s0.pgm cornell.rad > q0.hdr
"$q" $V -E zero.pgm -Ed 0 cornell.rad > q00.hdr
[ -s q0.hdr ] && cmp -s <(body q0.hdr) <(body q00.hdr) && ok "-Ed 0 is no refinement" || bad "-Ed 0 changed the picture"
"$q" $V -E zero.pgm -Ed 0.1 -Ep s1.pgm -t 100 cornell.rad > q1.hdr 2> q1.log
n0=$(hval q0.hdr SAMPLED_PIXELS) n1=$(hval q1.hdr SAMPLED_PIXELS)
[ "$n0" = 256 ] && [ "$n1" -gt $((3 * n0)) ] && ok "refinement adds samples: $n0 -> $n1" || bad "samples $n0 -> $n1"
grep -q "^qsrpict: -Ed 0.1: [0-9]* passes added $((n1 - n0)) samples where neighbours differ: $n1 samples" q1.log &&
	ok "-t reports the refinement" || bad "-t report: $(grep Ed q1.log)"
hval q1.hdr SAMPLING | grep -q -- "-Ed 0.1$" && ok "SAMPLING= names -Ed" || bad "SAMPLING= $(hval q1.hdr SAMPLING)"
# The header's count is the picture's: nconv counts the sampled pixels it reads.
"$bin/nconv" -t q1.hdr > r1.hdr 2> n1.log
grep -q "^nconv: nc, $n1 samples of 128x128" n1.log && ok "SAMPLED_PIXELS= is the true count" || bad "nconv: $(cat n1.log)"
"$bin/nconv" q0.hdr > r0.hdr
# Every sample of the unrefined plan is still sampled, with the same value (direct light only).
px() { tail -c 16384 "$1" | od -A n -v -t u1 -w1; }
[ -s s0.pgm ] && [ -s s1.pgm ] && [ "$(paste <(px s0.pgm) <(px s1.pgm) | awk '$1 == 255 && $2 != 255' | wc -l)" = 0 ] &&
	[ "$(px s0.pgm | grep -c 255)" = "$n0" ] && [ "$(px s1.pgm | grep -c 255)" = "$n1" ] &&
	ok "refined samples include the unrefined ones" || bad "an unrefined sample is gone"
# Reconstructed against every pixel traced: refinement lowers the error.
"$bin/imgcmp" -j -ny ref.hdr r0.hdr r1.hdr > m.json || bad "imgcmp"
python3 - m.json <<'PY' && ok "refinement lowers the reconstruction error" || bad "refined error not lower: $(cat m.json)"
import json, sys
r = json.load(open(sys.argv[1]))["results"]
assert r[1]["flip_mean"] < 0.8 * r[0]["flip_mean"] and r[1]["rmse"] < r[0]["rmse"], r
PY
# The same picture for every thread count.
"$q" $V -E zero.pgm -Ed 0.1 -n 1 cornell.rad > n1.hdr
"$q" $V -E zero.pgm -Ed 0.1 -n 3 cornell.rad > n3.hdr
[ -s n1.hdr ] && cmp -s <(body n1.hdr) <(body n3.hdr) && cmp -s <(body n1.hdr) <(body q1.hdr) && ok "-n 1, 2, 3: the same picture" || bad "thread counts differ"
# With the ambient cache and anchors: runs, and is a valid sparse picture.
"$q" $V -ab 1 -ad 64 -as 0 -E zero.pgm -Ed 0.1 cornell.rad > a1.hdr && "$bin/nconv" a1.hdr > /dev/null &&
	ok "-ab 1 with anchors" || bad "-ab 1 -Ed"

# Bad uses: one line, exit 1, no output file.
err() { # want, then the command
	local want=$1; shift
	local out rc
	out=$("$@" 2>&1 >/dev/null); rc=$?
	[ $rc -eq 1 ] && [ "$out" = "$want" ] && ok "error: $want" || bad "rc $rc, \"$out\" (want \"$want\")"
}
err 'qsrpict: fatal - bad contrast "-1" for option -Ed' "$q" $V -E zero.pgm -Ed -1 cornell.rad
err 'qsrpict: fatal - bad contrast "x" for option -Ed' "$q" $V -E zero.pgm -Ed x cornell.rad
err 'qsrpict: fatal - -Ed refines quadtree leaves: it needs -Em quadtree or -Em corners' "$q" $V -E zero.pgm -Em adaptive -Ed 0.1 cornell.rad
err 'qsrpict: fatal - -Ed refines the plan by the traced values: not with -Er or -Ec' "$q" $V -E zero.pgm -Ed 0.1 -Er rays.txt cornell.rad
err 'qsrpict: fatal - the -E* options need a guide (-E file or -Eg step)' "$q" $V -Ed 0.1 cornell.rad
[ ! -e rays.txt ] && ok "no rays file made" || bad "rays file made by a failed run"
exit $fail
