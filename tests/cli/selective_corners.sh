#!/bin/bash
# selective_corners.sh: qsrpict -Em corners (the quadtree sampled at its leaves' corners: rpict's
# -ps grid of -Ex, cells split where the guide has an edge, -Ed as rpict's -pt): with a quiet guide
# it is rpict's -ps/-pt picture, with an all-edge guide the -ps 1 picture; it traces every edge
# pixel, counts its pixels truly, has a lower error than srpict on the Cornell box, gives
# the same picture for every thread count, recovers, and refuses bad uses.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
pgm 128 128 0 > zero.pgm
pgm 128 128 255 > all.pgm
V="-vf cornell.vf -x 128 -y 128 -pj 0 -w-"

"$q" $V -ps 1 cornell.rad > ref.hdr
"$q" $V -ps 8 -pt 0.05 cornell.rad > ps8.hdr
"$q" $V -E zero.pgm -Em corners -Ex 8 -Ed 0.05 cornell.rad > z8.hdr
[ -s z8.hdr ] && cmp -s <(body ps8.hdr) <(body z8.hdr) && ok "quiet guide, -Ex 8 -Ed 0.05: rpict's -ps 8 -pt 0.05" ||
	bad "quiet guide differs from -ps 8"
"$q" $V -E all.pgm -Em corners -Ex 16 -Ed 0.1 cornell.rad > a16.hdr
[ -s a16.hdr ] && cmp -s <(body ref.hdr) <(body a16.hdr) && ok "all-edge guide: the -ps 1 picture" || bad "all-edge guide differs from -ps 1"

# A guide with edges where the picture has them (snapshot's edge map of this view).
"$bin/snapshot" -vf cornell.vf -x 128 -y 128 -E edges.pgm cornell.rad 2> /dev/null || bad "snapshot"
"$q" $V -E edges.pgm -Em corners -Ex 8 -Ep s.pgm -Eq t.pgm -t 100 cornell.rad > c.hdr 2> c.log
# It decides what it traces as it goes: the count is in RENDER_STATS (a file) and -t's report.
"$q" $V -E edges.pgm -Em corners -Ex 8 -o cf.hdr cornell.rad
n=$(hval cf.hdr RENDER_STATS | awk '{print $3}')
px() { tail -c 16384 "$1" | od -A n -v -t u1 -w1; }
[ -n "$n" ] && [ -z "$(hval c.hdr TRACED_PIXELS)" ] && [ "$(px s.pgm | grep -c 255)" = "$n" ] &&
	ok "RENDER_STATS= and -Ep agree: $n" || bad "RENDER_STATS= $n, -Ep $(px s.pgm | grep -c 255)"
grep -q "^qsrpict: corners: [0-9]* rays, $n samples" c.log && ok "-t counts the same pixels" || bad "-t: $(grep corners: c.log)"
# A band's last grid row is the next band's first: traced once (only a chunk's right column is
# traced again by the chunk beside it), so primary rays exceed the pixels kept by under 5%.
pr=$(sed -n 's/.*rays: \([0-9]*\) primary.*/\1/p' c.log)
[ -n "$pr" ] && [ $((100 * pr)) -lt $((105 * n)) ] && ok "grid rows traced once: $pr primary rays for $n pixels" ||
	bad "$pr primary rays for $n pixels"
[ "$(paste <(px edges.pgm) <(px s.pgm) | awk '$1 > 25 && $2 != 255' | wc -l)" = 0 ] &&
	ok "every edge pixel is traced" || bad "an edge pixel was interpolated"
hval c.hdr SAMPLING | grep -q "^corners -Et 0.1 -En 1 -Ex 8$" && ok "SAMPLING= corners" || bad "SAMPLING= $(hval c.hdr SAMPLING)"
[ -s t.pgm ] && ok "-Eq draws the cells" || bad "no -Eq picture"
# With -Ed the count is known at the end: in RENDER_STATS, not TRACED_PIXELS.
"$q" $V -E edges.pgm -Em corners -Ex 8 -Ed 0.05 -Ep sd.pgm -o cd.hdr cornell.rad
nd=$(hval cd.hdr RENDER_STATS | awk '{print $3}')
[ "$(px sd.pgm | grep -c 255)" = "$nd" ] && [ "$nd" -gt "$n" ] &&
	ok "-Ed 0.05 traces more ($n -> $nd), counted in RENDER_STATS" || bad "-Ed count: $nd, $(hval cd.hdr RENDER_STATS)"
# Against every pixel traced: the contrast test finds what the guide misses, so the error is lower
# than srpict's 4x4 plan on the same guide.
"$q" $V -E edges.pgm -Em adaptive -o sr.hdr cornell.rad
ns=$(hval sr.hdr TRACED_PIXELS)
"$bin/imgcmp" -j -ny ref.hdr sr.hdr cd.hdr > m.json || bad "imgcmp"
python3 - m.json "$ns" "$nd" <<'PY' && ok "corners -Ex 8 -Ed 0.05: lower error than srpict" || bad "not better than srpict: $(cat m.json)"
import json, sys
r = json.load(open(sys.argv[1]))["results"]
assert r[1]["flip_mean"] < 0.7 * r[0]["flip_mean"] and r[1]["rmse"] < 0.7 * r[0]["rmse"], r
PY
# The same picture for every thread count, with the ambient cache too.
for n in 1 3; do "$q" $V -ab 1 -ad 64 -as 16 -E edges.pgm -Em corners -Ed 0.1 -n $n cornell.rad > t$n.hdr; done
[ -s t1.hdr ] && cmp -s <(body t1.hdr) <(body t3.hdr) && ok "-ab 1, -n 1 and 3: the same picture" || bad "thread counts differ"
# Interrupted and recovered: the same picture.
head -c 20000 c.hdr > part.hdr
"$q" $V -E edges.pgm -Em corners -Ex 8 -ro part.hdr cornell.rad && cmp -s <(body part.hdr) <(body c.hdr) &&
	ok "-ro recovers a corners picture" || bad "recovery differs"

expect 1 'qsrpict: fatal - maximum leaf size 8 is smaller than the minimum 16' "$q" $V -E edges.pgm -Em corners -En 16 -Ex 8 cornell.rad
expect 1 'qsrpict: fatal - -Em corners plans as it traces: not with -Er or -Ec' "$q" $V -E edges.pgm -Em corners -Er rays.txt cornell.rad
[ ! -e rays.txt ] && ok "no rays file made" || bad "a rays file from a refused run"
expect 1 'qsrpict: fatal - -Ed refines quadtree leaves: it needs -Em quadtree or -Em corners' "$q" $V -E edges.pgm -Em full -Ed 0.1 cornell.rad
exit $fail
