#!/bin/bash
# selective_quadtree.sh: qsrpict -E guide (the paper's quadtree): samples per leaf for zero, ones and
# one-pixel guides, the sparse sample picture and its header, the same picture for every thread
# count and run, recovery, the plan pictures, and the errors (guide size, options, no clobbering).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"

# Guides as binary PGM: pgm W H VALUE (0-255) > file; pixel W H X ROW > file (one 255 pixel).
pgm() { printf 'P5\n%d %d\n255\n' "$1" "$2"; head -c $(($1 * $2)) /dev/zero | tr '\0' "\\$(printf %03o "$3")"; }
pixel() {
	local hdr; hdr=$(printf 'P5\n%d %d\n255\n' "$1" "$2")
	{ printf '%s\n' "$hdr"; head -c $(($1 * $2)) /dev/zero; } > pixel.tmp
	printf '\377' | dd of=pixel.tmp bs=1 seek=$((${#hdr} + 1 + $4 * $1 + $3)) conv=notrunc status=none
	cat pixel.tmp
}
# A guide with a diagonal line and a ring, ASCII PGM.
awk 'BEGIN{w=64;h=64;print "P2"; print w, h; print 255; for(r=0;r<h;r++){l=""; for(x=0;x<w;x++){v=0;
	if (x==int(r*0.9)) v=255; dx=x-40;dy=r-22; d=sqrt(dx*dx+dy*dy); if (d>9.5&&d<10.5) v=200; l=l" "v}; print l}}' > pat.pgm
pgm 64 64 0 > zero.pgm
pgm 64 64 255 > ones.pgm
pixel 64 64 21 37 > one.pgm
pgm 100 100 0 > guide.png.pgm
V="-vf cornell.vf -x 64 -y 64 -w-"

# --- leaves: zero guide = one sample per maximum-size leaf, ones = every pixel, one pixel = a leaf of 1
"$q" $V -E zero.pgm cornell.rad > zero.hdr
[ "$(hval zero.hdr SAMPLED_PIXELS)" = 64 ] && ok "all-zero guide: 64 samples (8x8 leaves)" || bad "all-zero: $(hval zero.hdr SAMPLED_PIXELS)"
"$q" $V -E zero.pgm -Ex 16 cornell.rad > zero16.hdr
[ "$(hval zero16.hdr SAMPLED_PIXELS)" = 16 ] && ok "all-zero guide, -Ex 16: 16 samples" || bad "all-zero -Ex 16: $(hval zero16.hdr SAMPLED_PIXELS)"
"$q" $V -E ones.pgm cornell.rad > ones.hdr
[ "$(hval ones.hdr SAMPLED_PIXELS)" = 4096 ] && ok "all-ones guide: every pixel" || bad "all-ones: $(hval ones.hdr SAMPLED_PIXELS)"
"$q" $V -E one.pgm -Ep one_samples.pgm cornell.rad > one.hdr
# 63 whole tiles + 10 leaves in the tile holding the edge pixel (8 -> 4 -> 2 -> 1)
[ "$(hval one.hdr SAMPLED_PIXELS)" = 73 ] && ok "single edge pixel: 63 + 10 leaves" || bad "single edge pixel: $(hval one.hdr SAMPLED_PIXELS)"
# The sample picture has the edge pixel (21, row 37 from the top) set.
off=$(( $(wc -c < one_samples.pgm) - 4096 + 37 * 64 + 21 ))
[ "$(od -A n -t u1 -j $off -N 1 one_samples.pgm | tr -d ' ')" = 255 ] && ok "single edge pixel: sampled there" || bad "edge pixel not sampled"

# --- the all-ones sparse picture holds the -ps 1 picture's pixels; full mode is -ps 1 exactly
"$q" $V -ps 1 cornell.rad > ps1.hdr
"$q" $V -E ones.pgm -Em full cornell.rad > full.hdr
[ -s ps1.hdr ] && cmp -s <(body ps1.hdr) <(body full.hdr) && ok "-Em full = -ps 1, byte for byte" || bad "-Em full differs from -ps 1"
"$bin/pcompare" -m 1e-6 -r 1e-6 ps1.hdr ones.hdr > cmp.txt && ok "all-ones sparse picture = -ps 1 pixels" || bad "all-ones vs -ps 1: $(cat cmp.txt)"
[ -z "$(hval full.hdr SAMPLED_PIXELS)" ] && [ "$(hval full.hdr TRACED_PIXELS)" = 4096 ] && ok "full mode writes a full picture" || bad "full mode header"

# --- the header: command, VIEW=, guide, plan, SAMPLED_PIXELS=, and the rays and time for files
"$q" $V -E pat.pgm -o pat.hdr cornell.rad
n=$(hval pat.hdr SAMPLED_PIXELS)
hdr pat.hdr | grep -q '^qsrpict -vf cornell.vf -x 64 -y 64 -w- -E pat.pgm -o pat.hdr$' \
	&& hdr pat.hdr | grep -q '^VIEW= -vtv -vp 278 273 -800' && [ "$(hval pat.hdr GUIDE)" = pat.pgm ] \
	&& [ "$(hval pat.hdr SAMPLING)" = "quadtree -Et 0.1 -En 1 -Ex 8" ] && [ "$n" -gt 64 ] && [ "$n" -lt 4096 ] \
	&& ok "sparse header ($n samples)" || bad "sparse header: $(hdr pat.hdr)"
stats=$(hval pat.hdr RENDER_STATS)
echo "$stats" | grep -Eq "^[0-9]+ rays, $n samples \([0-9.]+% of pixels\), [0-9.]+ s *$" && ok "RENDER_STATS filled in: $stats" || bad "RENDER_STATS: '$stats'"
# The same through a pipe: the plan's lines, no RENDER_STATS (a pipe cannot be rewritten)
"$q" $V -E pat.pgm cornell.rad | cat > piped.hdr
[ -s pat.hdr ] && cmp -s <(body pat.hdr) <(body piped.hdr) && [ -z "$(hval piped.hdr RENDER_STATS)" ] && [ "$(hval piped.hdr SAMPLED_PIXELS)" = "$n" ] \
	&& ok "streams through a pipe" || bad "piped picture differs"
# Sampled pixels are never (0,0,0,0); the count of nonzero RGBE pixels is SAMPLED_PIXELS: flat
# scanlines (-x 16 is below the RLE minimum) make the pixels countable with od.
pgm 16 16 255 > ones16.pgm; pgm 16 16 0 > zero16.pgm
"$q" -vf cornell.vf -x 16 -y 16 -w- -E ones16.pgm cornell.rad > flat.hdr
nz=$(body flat.hdr | tail -n +2 | od -A n -t u4 -v -w4 | awk '$1 != 0' | wc -l)
[ "$nz" = 256 ] && ok "every sample is encoded nonzero (black samples too)" || bad "nonzero pixels $nz of 256"
"$q" -vf cornell.vf -x 16 -y 16 -w- -E zero16.pgm -Ex 4 cornell.rad > flat0.hdr
nz=$(body flat0.hdr | tail -n +2 | od -A n -t u4 -v -w4 | awk '$1 != 0' | wc -l)
[ "$nz" = 16 ] && ok "unsampled pixels are (0,0,0,0)" || bad "nonzero pixels $nz of 256, want 16"

# --- the same picture for every thread count, run to run, and with jitter off
for t in 1 2 3 7; do "$q" $V -E pat.pgm -n $t cornell.rad > n$t.hdr; done
"$q" $V -E pat.pgm -n 2 cornell.rad > n2b.hdr
[ "$(hval n1.hdr SAMPLED_PIXELS)" = "$n" ] && cmp -s <(body n1.hdr) <(body n2.hdr) && cmp -s <(body n1.hdr) <(body n3.hdr) && cmp -s <(body n1.hdr) <(body n7.hdr) \
	&& cmp -s <(body n2.hdr) <(body n2b.hdr) && ok "same picture for -n 1/2/3/7 and run to run" || bad "threads or runs change the picture"

# --- recovery of an interrupted sparse picture
size=$(wc -c < pat.hdr)
head -c $((size * 2 / 3)) pat.hdr > part.hdr
"$q" $V -E pat.pgm -ro part.hdr cornell.rad
cmp -s <(body pat.hdr) <(body part.hdr) && [ "$(hval part.hdr SAMPLED_PIXELS)" = "$n" ] && ok "-ro recovers a sparse picture" || bad "-ro sparse result differs"

# --- the plan pictures
"$q" $V -E pat.pgm -Eq tree.png -Ep samples.pgm cornell.rad > /dev/null
[ -s tree.png ] && [ "$(head -c 2 samples.pgm)" = P5 ] && ok "-Eq and -Ep write their pictures" || bad "-Eq/-Ep pictures missing"
ones=$(tail -c 4096 samples.pgm | od -A n -t u1 -v -w1 | awk '$1 != 0' | wc -l)
[ "$ones" = "$n" ] && ok "-Ep marks exactly the $n samples" || bad "-Ep marks $ones pixels, want $n"

# --- errors: one line, exit 1, nothing written or overwritten
mv guide.png.pgm guide.png # a PGM under a misleading name: OIIO reads it by its contents
echo keep > existing.hdr
expect 1 'qsrpict: fatal - guide.png: guide is 100x100, picture is 512x512' $q -vf cornell.vf -x 512 -y 512 -E guide.png -w- cornell.rad
expect 1 'qsrpict: fatal - guide.png: guide is 100x100, picture is 512x512' $q -vf cornell.vf -x 512 -y 512 -E guide.png -o new.hdr -Eq newtree.png -w- cornell.rad
[ "$(cat existing.hdr)" = keep ] && [ ! -e new.hdr ] && [ ! -e newtree.png ] && ok "guide size error: nothing overwritten or made" || bad "guide size error touched files"
expect 1 'qsrpict: fatal - output file "existing.hdr" exists (qsrpict never overwrites)' $q $V -E zero.pgm -o existing.hdr cornell.rad
expect 1 'qsrpict: fatal - output file "tree.png" exists (qsrpict never overwrites)' $q $V -E zero.pgm -Eq tree.png cornell.rad
expect 1 'qsrpict: fatal - the -E* options need a guide (-E file or -Eg step)' $q $V -Et 0.3 cornell.rad
expect 1 'qsrpict: fatal - maximum leaf size 12 is not a power of two' $q $V -E zero.pgm -Ex 12 cornell.rad
expect 1 'qsrpict: fatal - maximum leaf size 4 is smaller than the minimum 8' $q $V -E zero.pgm -En 8 -Ex 4 cornell.rad
expect 1 'qsrpict: fatal - bad mode "tree" for option -Em (quadtree, corners, adaptive or full)' $q $V -E zero.pgm -Em tree cornell.rad
expect 1 'qsrpict: fatal - bad number "x" for option -Et' $q $V -E zero.pgm -Et x cornell.rad
expect 2 'qsrpict: fatal - nothere.png: cannot open guide: No such file or directory' $q $V -E nothere.png cornell.rad
echo "not an image" > junk.png
"$q" $V -E junk.png cornell.rad > out.hdr 2> err.txt; rc=$?
[ $rc -eq 1 ] && grep -q '^qsrpict: fatal - junk.png: cannot read guide' err.txt && [ ! -s out.hdr ] && ok "unreadable guide" || bad "unreadable guide: rc $rc $(cat err.txt)"
"$q" -defaults | grep -q '^-Em quadtree ' && "$q" -defaults | grep -q '^-Et 0.1 ' && ok "-defaults lists the -E options" || bad "-defaults"

# --- -t reports samples, fraction, rays and time
"$q" $V -E pat.pgm -t 100 cornell.rad 2> t.txt > /dev/null
grep -q "^qsrpict: quadtree plan from pat.pgm: $n samples, [0-9.]*% of 4096 pixels" t.txt \
	&& grep -Eq "^qsrpict: quadtree: [0-9]+ rays, $n samples \([0-9.]+% of pixels\), [0-9.]+ s" t.txt \
	&& ok "-t report" || bad "-t report: $(cat t.txt)"
exit $fail
