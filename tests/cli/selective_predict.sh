#!/bin/bash
# selective_predict.sh: qsrpict -Eb (the -ps plan's prediction test: a split cell whose new samples
# its corners' bilinear interpolation predicts is interpolated, not split again), with rpict's plan
# and with -Em corners: it traces fewer pixels, the same picture for -n 1 and -n 2, tiles merge to
# the one render's bytes, off it changes nothing, and it is refused where it cannot apply.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 64 -y 64 -ab 0 -w-"
n_of() { hval "$1" RENDER_STATS | awk '{print $3}'; }
# rpict's plan has no RENDER_STATS: -t's report counts its primary rays.
rays_of() { sed -n 's/.*rays: \([0-9]*\) primary.*/\1/p' "$1" | tail -n 1; }

"$q" $V -ps 8 -pt .05 -t 1000 -o ps.hdr cornell.rad 2> ps.log
"$q" $V -ps 8 -pt .05 -Eb 0 -o off.hdr cornell.rad
cmp -s <(body ps.hdr) <(body off.hdr) && ok "-Eb 0: rpict's -ps 8 -pt .05 picture" || bad "-Eb 0 changed the picture"
for n in 1 2; do "$q" $V -ps 8 -pt .05 -Eb .05 -n $n -t 1000 -o p$n.hdr cornell.rad 2> p$n.log; done
[ -s p1.hdr ] && cmp -s <(body p1.hdr) <(body p2.hdr) && ok "-ps 8 -Eb .05: -n 1 and -n 2 the same picture" ||
	bad "-Eb: thread counts differ"
np=$(rays_of ps.log) nb=$(rays_of p1.log)
[ -n "$np" ] && [ -n "$nb" ] && [ "$nb" -lt "$np" ] && ok "-Eb .05 traces fewer primary rays ($np -> $nb)" ||
	bad "-Eb primary rays: $np -> $nb"

# With the corners mode's traced guide, and tiled.
for n in 1 2; do "$q" $V -Eg 4 -Em corners -Ex 8 -Ed .05 -Eb .05 -n $n -o c$n.hdr cornell.rad; done
[ -s c1.hdr ] && cmp -s <(body c1.hdr) <(body c2.hdr) && ok "-Em corners -Eb .05: -n 1 and -n 2 the same picture" ||
	bad "-Em corners -Eb: thread counts differ"
"$q" $V -Eg 4 -Em corners -Ex 8 -Ed .05 -o cd.hdr cornell.rad
nc=$(n_of cd.hdr) ncb=$(n_of c1.hdr)
[ -n "$nc" ] && [ -n "$ncb" ] && [ "$ncb" -lt "$nc" ] && ok "-Em corners -Eb .05 traces fewer pixels ($nc -> $ncb)" ||
	bad "corners -Eb pixels: $nc -> $ncb"
tiles=()
for i in 0 1 2 3; do
	"$q" $V -ps 8 -pt .05 -Eb .05 -pT 2 2 $i -o t$i.hdr cornell.rad || bad "tile $i"
	tiles+=(t$i.hdr)
done
"$bin/qsrmerge" -o merged.hdr "${tiles[@]}" 2> err.txt && cmp -s <(body p1.hdr) <(body merged.hdr) &&
	ok "-Eb: 4 tiles merged are the one render's bytes" || bad "-Eb tiles differ from the one render ($(cat err.txt))"

expect 1 "qsrpict: fatal - -Eb tests the -ps plan's split cells: it needs -ps 2 or more" \
	"$q" $V -ps 1 -Eb .05 cornell.rad
expect 1 "qsrpict: fatal - -Eb tests the -ps plan's split cells: with a guide it needs -Em corners" \
	"$q" $V -Eg 4 -Em quadtree -Eb .05 cornell.rad
expect 1 "qsrpict: fatal - -Eb with -Em corners cuts -Ed's contrast test short: it needs -Ed" \
	"$q" $V -Eg 4 -Em corners -Eb .05 cornell.rad
expect 1 "qsrpict: fatal - bad threshold \"x\" for option -Eb" "$q" $V -Eb x cornell.rad
exit $fail
