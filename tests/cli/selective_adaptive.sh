#!/bin/bash
# selective_adaptive.sh: qsrpict -E guide -Em adaptive (srpict's baseline, paper section 5): rays at
# the corners of 4x4 blocks, interpolation where the guide is quiet, every pixel where it is not;
# a full picture, the same for every thread count; the plan pictures.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
awk 'BEGIN{w=64;h=64;print "P2"; print w, h; print 255; for(r=0;r<h;r++){l=""; for(x=0;x<w;x++){v=0;
	if (x==int(r*0.9)) v=255; dx=x-40;dy=r-22; d=sqrt(dx*dx+dy*dy); if (d>9.5&&d<10.5) v=200; l=l" "v}; print l}}' > pat.pgm
pgm 64 64 0 > zero.pgm
pgm 64 64 255 > ones.pgm
V="-vf cornell.vf -x 64 -y 64 -w-"

# A quiet guide: the corners of the 4x4 blocks only (columns and rows 0 4 ... 60 63), interpolated
# as rpict's -ps 4 interpolates when no two samples differ (-pt huge; inside a closed room with
# -av, so that no sample is black, which any threshold calls different): byte for byte.
printf 'void light bright 0 0 3 10 10 10\nbright sphere lamp 0 0 4 2 8 1 1.5\n' > room.rad
printf 'void plastic grey 0 0 5 .5 .6 .7 0 0\ngrey sphere room 0 0 4 0 0 0 20\n' >> room.rad
R="-vp 0 0 0 -vd 0 1 0 -vh 60 -vv 60 -x 64 -y 64 -av .1 .1 .1"
"$q" $R -E zero.pgm -Em adaptive room.rad > zero.hdr
"$q" $R -ps 4 -pt 1e30 room.rad > ps4.hdr
[ "$(hval zero.hdr TRACED_PIXELS)" = 289 ] && [ -z "$(hval zero.hdr SAMPLED_PIXELS)" ] && ok "quiet guide: 17 x 17 block corners" || bad "quiet guide traced $(hval zero.hdr TRACED_PIXELS)"
[ -s ps4.hdr ] && cmp -s <(body zero.hdr) <(body ps4.hdr) && ok "quiet guide = -ps 4 without refinement, byte for byte" || bad "quiet guide differs from -ps 4 -pt 1e30"
# Edges everywhere: every pixel, the -ps 1 picture.
"$q" $V -E ones.pgm -Em adaptive cornell.rad > ones.hdr
"$q" $V -ps 1 cornell.rad > ps1.hdr
[ "$(hval ones.hdr TRACED_PIXELS)" = 4096 ] && cmp -s <(body ones.hdr) <(body ps1.hdr) && ok "edges everywhere = -ps 1" || bad "all-edge adaptive differs from -ps 1"
# A real guide: between the two, every edge pixel traced.
"$q" $V -E pat.pgm -Em adaptive -Ep traced.pgm -Eq cells.png cornell.rad > pat.hdr
n=$(hval pat.hdr TRACED_PIXELS)
[ "$n" -gt 289 ] && [ "$n" -lt 4096 ] && [ "$(hval pat.hdr SAMPLING)" = "adaptive -Et 0.1 (4x4 blocks)" ] && ok "edge guide: $n rays" || bad "edge guide: $n"
marked=$(tail -c 4096 traced.pgm | od -A n -t u1 -v -w1 | awk '$1 != 0' | wc -l)
[ "$marked" = "$n" ] && [ -s cells.png ] && ok "-Ep marks the $n traced pixels; -Eq draws the blocks" || bad "-Ep marks $marked, want $n"
# Every edge pixel of the guide is traced (pat.pgm is ASCII: compare through awk).
missed=$(awk 'NR==FNR { if (FNR > 3) for (i = 1; i <= NF; ++i) g[k++] = $i; next } { t[m++] = $1 }
	END { for (i = 0; i < k; ++i) if (g[i] > 25 && t[i] == 0) ++miss; print miss + 0 }' pat.pgm <(tail -c 4096 traced.pgm | od -A n -t u1 -v -w1))
[ "$missed" = 0 ] && ok "every edge pixel traced" || bad "$missed edge pixels not traced"
for t in 1 2 5; do "$q" $V -E pat.pgm -Em adaptive -n $t cornell.rad > n$t.hdr; done
[ -s n1.hdr ] && cmp -s <(body n1.hdr) <(body n2.hdr) && cmp -s <(body n1.hdr) <(body n5.hdr) && cmp -s <(body n1.hdr) <(body pat.hdr) \
	&& ok "same picture for -n 1/2/5 and run to run" || bad "threads change the adaptive picture"
# Recovery: the interpolation of the first recovered rows reads the block row above.
size=$(wc -c < pat.hdr)
head -c $((size / 2)) pat.hdr > part.hdr
"$q" $V -E pat.pgm -Em adaptive -ro part.hdr cornell.rad
cmp -s <(body pat.hdr) <(body part.hdr) && ok "-ro recovers an adaptive picture" || bad "-ro adaptive result differs"
"$q" $V -E pat.pgm -o sparse.hdr cornell.rad
head -c $(($(wc -c < sparse.hdr) / 2)) sparse.hdr > sparse_part.hdr
"$q" $V -E pat.pgm -Em adaptive -ro sparse_part.hdr cornell.rad 2> err.txt; rc=$?
[ $rc -eq 1 ] && grep -q 'sparse_part.hdr: not a picture of the adaptive mode' err.txt && ok "a sparse picture is not recovered as adaptive" || bad "recovery mode check: $rc $(cat err.txt)"
exit $fail
