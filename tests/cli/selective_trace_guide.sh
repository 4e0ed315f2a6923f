#!/bin/bash
# selective_trace_guide.sh: qsrpict -Eg (the guide traced in the scene, selective/trace_guide.h)
# with -Em corners on the Cornell box 128x128: an error against the full render close to the
# snapshot-guided one at the same settings, with fewer samples than -ps 1; the guide's rays
# reported apart and counted in the totals; -Eo writes the guide, the same at -ab 1 as at -ab 0
# and for every thread count; recovery; bad uses refused in one line, nothing replaced.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 128 -y 128 -pj 0 -w-"
S="-Em corners -Ex 8 -Ed 0.05"
npix=16384

"$q" $V -ps 1 cornell.rad > ref.hdr
"$q" $V -Eg 4 $S -Eo g.pgm -Ep s.pgm -Eq t.pgm -t 100 -o g.hdr cornell.rad 2> g.log || bad "qsrpict -Eg 4"
n=$(hval g.hdr RENDER_STATS | awk '{print $3}')
# At 128 pixels the box is mostly edges (rpict's own -ps 4 -pt 0.05 traces 70%): measured 14071
# samples, 15502 primary rays with the guide's.
[ -n "$n" ] && [ "$n" -lt $((npix * 92 / 100)) ] && ok "-Eg 4 corners: $n samples of $npix" || bad "samples: $n"
hval g.hdr GUIDE | grep -qx "traced -Eg 4" && ok "GUIDE= traced -Eg 4" || bad "GUIDE= $(hval g.hdr GUIDE)"
# The grid: columns and rows 0, 4, ..., 124 and 127: 33 x 33 primary rays, in the totals too.
gp=$(sed -n 's/.*guide traced every 4 pixels: \([0-9]*\) primary rays.*/\1/p' g.log)
pr=$(sed -n 's/.*rays: \([0-9]*\) primary.*/\1/p' g.log)
[ "$gp" = 1089 ] && [ -n "$pr" ] && [ "$pr" -ge $((n + gp)) ] && [ "$pr" -lt "$npix" ] &&
	ok "-t: the guide's 1089 primary rays, counted in the $pr" || bad "-t: guide '$gp', primary '$pr'"
hval g.hdr RENDER_STATS | grep -q ", guide 1089 primary rays" && ok "RENDER_STATS= names the guide's rays" ||
	bad "RENDER_STATS= $(hval g.hdr RENDER_STATS)"
[ -s s.pgm ] && [ -s t.pgm ] && ok "-Ep and -Eq with -Eg" || bad "no -Ep/-Eq pictures"

# -Eo: a PGM of the picture's size, edges and quiet pixels both, the same for 1 and 3 threads and
# at -ab 1 (the guide is traced with -av alone).
px() { tail -c $npix "$1" | od -A n -v -t u1 -w1; }
head -c 2 g.pgm | grep -q P5 && sed -n 3p g.pgm | grep -qx "128 128" &&
	[ "$(px g.pgm | awk '$1 == 255' | wc -l)" -gt 500 ] && [ "$(px g.pgm | awk '$1 == 0' | wc -l)" -gt 3000 ] &&
	ok "-Eo: a 128x128 PGM with edges and quiet pixels" || bad "-Eo picture"
[ "$(paste <(px g.pgm) <(px s.pgm) | awk '$1 > 25 && $2 != 255' | wc -l)" = 0 ] &&
	ok "every edge pixel of the traced guide is traced" || bad "an edge pixel of the traced guide was interpolated"
"$q" $V -Eg 4 $S -n 1 -Eo g1.pgm cornell.rad > g1.hdr
"$q" $V -Eg 4 $S -n 3 -Eo g3.pgm cornell.rad > g3.hdr
cmp -s <(px g.pgm) <(px g1.pgm) && cmp -s <(px g1.pgm) <(px g3.pgm) && cmp -s <(body g1.hdr) <(body g3.hdr) &&
	ok "-n 1 and 3: the same guide and picture" || bad "thread counts differ"
"$q" $V -ab 1 -ad 32 -as 8 -Eg 4 $S -Eo ga.pgm cornell.rad > ga.hdr
cmp -s <(px g.pgm) <(px ga.pgm) && ok "-ab 1: the -ab 0 guide" || bad "-ab 1 changes the guide"

# With an ambient file: the cache set aside for the guide and made again keeps the file, which
# a later run reads back.
W="-vf cornell.vf -x 64 -y 64 -w- -ab 1 -ad 32 -as 8"
"$q" $W -Eg 4 $S -af g.amb cornell.rad > ag.hdr && "$q" $W -ps 1 -af g.amb -t 100 cornell.rad 2> ar.log > ar.hdr &&
	grep -q "ambient: [0-9]* records ([0-9]* made here, [1-9][0-9]* from file" ar.log &&
	ok "-af with -Eg: $(sed -n 's/.*made here, \([0-9]*\) from file.*/\1/p' ar.log) records read back" || bad "-af with -Eg: $(grep ambient: ar.log)"

# Interrupted and recovered: the guide traced again, the same picture.
head -c 20000 g1.hdr > part.hdr
"$q" $V -Eg 4 $S -ro part.hdr cornell.rad && cmp -s <(body part.hdr) <(body g1.hdr) &&
	ok "-ro recovers a picture of the traced guide" || bad "recovery differs"

# Against the full render, close to snapshot's guide at the same settings (measured: traced
# FLIP 0.0005 with 15502 primary rays, snapshot 0.0016 with 13473).
files="g.hdr"
if [ -x "$bin/snapshot" ] && "$bin/snapshot" -vf cornell.vf -x 128 -y 128 -E edges.pgm cornell.rad 2> /dev/null; then
	"$q" $V -E edges.pgm $S -o e.hdr cornell.rad
	files="g.hdr e.hdr"
else
	echo "note: no snapshot here; the traced guide is held to its absolute bound only"
fi
"$bin/imgcmp" -j -ny ref.hdr $files > m.json || bad "imgcmp"
python3 - m.json <<'PY' && ok "FLIP against -ps 1 below 0.003, at most 1.5x snapshot's + 0.0005" || bad "error: $(cat m.json)"
import json, sys
r = json.load(open(sys.argv[1]))["results"]
assert r[0]["flip_mean"] < 0.003, r
if len(r) > 1:
    assert r[0]["flip_mean"] <= 1.5 * r[1]["flip_mean"] + 0.0005, r
PY

expect 1 'qsrpict: fatal - bad guide step "0" for option -Eg' "$q" $V -Eg 0 cornell.rad
expect 1 'qsrpict: fatal - bad guide step "x" for option -Eg' "$q" $V -Eg x cornell.rad
expect 1 'qsrpict: fatal - bad guide step "2000" for option -Eg' "$q" $V -Eg 2000 cornell.rad
expect 1 'qsrpict: fatal - -E reads the guide and -Eg traces it: give one of them' "$q" $V -Eg 4 -E g.pgm cornell.rad
expect 1 'qsrpict: fatal - -Eo writes the traced guide: it needs -Eg' "$q" $V -E g.pgm -Eo new.pgm cornell.rad
expect 1 'qsrpict: fatal - the -E* options need a guide (-E file or -Eg step)' "$q" $V -Eo new.pgm cornell.rad
expect 1 'qsrpict: fatal - -Eg traces the guide in the scene: not with -Er or -Ec' "$q" $V -Eg 4 -Er rays.txt cornell.rad
[ ! -e new.pgm ] && [ ! -e rays.txt ] && ok "refused runs make no files" || bad "a refused run made a file"
cp g.pgm keep.pgm
expect 1 'qsrpict: fatal - output file "g.pgm" exists (qsrpict never overwrites)' "$q" $V -Eg 4 -Eo g.pgm cornell.rad
cmp -s g.pgm keep.pgm && ok "an existing -Eo file is left alone" || bad "-Eo file replaced"
cp g.hdr keep.hdr
expect 1 'qsrpict: fatal - output file "g.hdr" exists (qsrpict never overwrites)' "$q" $V -Eg 4 $S -o g.hdr cornell.rad
cmp -s g.hdr keep.hdr && ok "an existing -o picture is left alone" || bad "-o picture replaced"
exit $fail
