#!/bin/bash
# suite_patterns.sh: Radiance's own regression scene "patterns" (../shared/radiance-tests: text,
# noise and colour patterns on nine disks, a brightdata luminaire, -ab 1) rendered with its
# reference's rpict options at 512x288 instead of 2048x1152, reduced 4 times with pfilt's Gaussian
# (pcompare -g 1 -u, which gives the suite's two pfilt passes' result to rRMS 0.009 on this
# picture) and compared with ref/patterns_def.hdr: channel means within 2%, relative RMS within
# 10% at the reference's 128x72. Stock rpict 6.1 at the same size: means within 0.11%, rRMS 0.020.
# Left out of the reference's options: -af (no ambient file) and -ms (the scene has no media;
# qsrpict refuses the option).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
suite="${QSR_SRC:?}/../shared/radiance-tests"
[ -f "$suite/patterns.rif" ] || { echo "skipped: Radiance's regression suite not found in $suite"; exit 0; }
cd "$suite" || exit 1
export RAYPATH=".:../radiance-lib"
opts="-vta -vp -0.2 3.07 2.78 -vd -2.64 -0.48 -1.25 -vh 66.6667 -vv 37.5 -x 512 -y 512 -dp 512
	-ar 49 -ds .2 -dj .9 -dt .1 -dc .5 -dr 1 -ss 1 -st .1 -ab 1 -aa .1 -ad 1536 -as 392
	-av 0.12 0.12 0.12 -lr 8 -lw 1e-4 -u+ -st .02 -ss 32 -ps 3 -pt .08 -ps 1"
# shellcheck disable=SC2086
if "$q" $opts basic.mat patterns.mat diorama_walls.rad closed_end.rad front_cap.rad disks.rad \
	rect_fixture.rad > "$tmp/patterns.hdr" 2> "$tmp/err.txt"; then
	if out=$("$bin/pcompare" -m 0.02 -f 0.10 -g 1 -u ref/patterns_def.hdr "$tmp/patterns.hdr"); then
		ok "the suite's patterns scene as its reference: $(echo "$out" | sed -n 3,4p | tr '\n' ' ')"
	else bad "patterns differs from the reference: $(echo "$out" | tr '\n' ' ')"; fi
else bad "qsrpict patterns: $(cat "$tmp/err.txt")"; fi
exit $fail
