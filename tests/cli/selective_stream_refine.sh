#!/bin/bash
# selective_stream_refine.sh: what kept the whole plan streams too: -Ed on the quadtree (refined
# band by band, its leaves and values in temporary files) renders 1000 x 9600 pixels under an
# address-space limit the test sets itself (ulimit -v 100 MB, one malloc arena), where the plan
# refined whole took 317 MB resident (before 2026-12-22), with the header's count the picture's;
# and the plan's pictures and the traced guide in formats written through OpenImageIO (-Eq .png,
# -Ep .tif, -Eo .exr) are written band by band: a tall picture's resident memory is a small one's
# (OpenImageIO's libraries alone take some 130 MB, so no address-space limit measures them).
set -u
guide=$(cd "$(dirname "$0")/lib" && pwd)/tall_guide.py # the pattern below, 128 rows
. "$(dirname "$0")/lib/qsrpict_test.sh"
# glibc reserves 64 MB of address space for each thread's malloc arena, which ulimit -v counts.
export MALLOC_ARENA_MAX=1
limit=100000 # KB
# The pattern of selective_stream_plan.sh: 128 rows, a line across, posts every 128 columns, nothing.
for s in 1000x9600 2000x9600 2000x256; do python3 "$guide" ${s%x*} ${s#*x} > g$s.pgm || { bad "guide $s not made"; exit 1; }; done
# The 1s of a binary PGM (the -Ep picture: the sampled pixels).
ones() { python3 -c 'import sys
d = open(sys.argv[1], "rb").read()
i = 0
for _ in range(4):  # P5, the comment (the command line), size, maxval
    i = d.index(b"\n", i) + 1
print(d[i:].count(b"\xff"))' "$1"; }

# -Ed at 1000 x 9600 under the limit: the -t report's count, the header's and the -Ep picture's
# are one, and the refinement added samples over passes that crossed bands.
(ulimit -v $limit && exec "$q" -vf cornell.vf -x 1000 -y 9600 -pa 0 -pj 0 -n 2 -w- -E g1000x9600.pgm -Ed 0.1 \
	-Ep ed.pgm -t 1000 cornell.rad > ed.hdr 2> ed.err)
rc=$? n=$(hval ed.hdr SAMPLED_PIXELS) p=$(ones ed.pgm 2> /dev/null)
line=$(grep "^qsrpict: -Ed 0.1: " ed.err)
passes=$(echo "$line" | sed -n 's/^qsrpict: -Ed 0.1: \([0-9]*\) passes added \([0-9]*\) samples.*: \([0-9]*\) samples.*/\1 \2 \3/p')
set -- $passes
if [ $rc -eq 0 ] && [ -n "$n" ] && [ "$n" = "$p" ] && [ $# -eq 3 ] && [ "$3" = "$n" ] && [ "$1" -ge 2 ] && [ "$2" -gt 0 ]; then
	ok "-Ed 1000 x 9600 under $limit KB: $1 passes added $2 samples, $n in all (header, -Ep, report)"
else
	bad "-Ed 1000 x 9600: rc $rc ($(tail -n 1 ed.err)); header $n, -Ep $p, report: $line"
fi
# The sparse picture reads as one: nconv counts what the header says.
"$bin/nconv" -t ed.hdr > /dev/null 2> nconv.err
grep -q "^nconv: nc, $n samples of 1000x9600" nconv.err && ok "nconv reads $n samples" || bad "nconv: $(cat nconv.err)"
rm -f ed.hdr ed.pgm

# OpenImageIO's outputs, tall against small: the resident memory of qsrpict (KB) under `rss`.
rss() { # OUT... then -- then qsrpict's arguments; rc and kb set
	local outs=()
	while [ "$1" != -- ]; do outs+=("$1"); shift; done
	shift
	rm -f "${outs[@]}"
	local r
	r=$(python3 -c 'import resource, subprocess, sys
r = subprocess.call(sys.argv[1:], stdout=subprocess.DEVNULL)
print(r, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$q" -vf cornell.vf -pa 0 -pj 0 -n 2 -w- "$@" cornell.rad 2> run.err)
	rc=${r% *} kb=${r#* }
}
if "$q" -vf cornell.vf -x 8 -y 8 -w- -Eg 4 -Eo probe.png cornell.rad > /dev/null 2>&1; then
	# The plan's pictures with the rays for another renderer (no render): before, 564 MB at
	# 2000 x 19200 against 134 MB at 2000 x 256.
	rss s.png s.tif -- -x 2000 -y 256 -E g2000x256.pgm -Er - -Eq s.png -Ep s.tif
	small_rc=$rc small=$kb
	rss t.png t.tif -- -x 2000 -y 9600 -E g2000x9600.pgm -Er - -Eq t.png -Ep t.tif
	if [ $small_rc -eq 0 ] && [ $rc -eq 0 ] && [ $((kb - small)) -lt 20000 ] && [ -s t.png ] && [ -s t.tif ]; then
		ok "-Eq .png, -Ep .tif at 2000 x 9600: $(((kb - small) / 1024)) MB more than at 2000 x 256"
	else
		bad "-Eq .png -Ep .tif: rc $small_rc/$rc, $small/$kb KB resident: $(tail -n 1 run.err)"
	fi
	# Their pixels are the plan's: the PNG's and the TIFF's as the binary PGMs qsr writes itself.
	"$q" -vf cornell.vf -x 2000 -y 256 -pa 0 -pj 0 -w- -E g2000x256.pgm -Er - -Eq s.pgm -Ep sp.pgm cornell.rad > /dev/null &&
		oiiotool s.png -o s_png.pgm 2> /dev/null && oiiotool s.tif -d uint8 -o s_tif.pgm 2> /dev/null &&
		cmp -s <(tail -c $((2000 * 256)) s.pgm) <(tail -c $((2000 * 256)) s_png.pgm) &&
		cmp -s <(tail -c $((2000 * 256)) sp.pgm) <(tail -c $((2000 * 256)) s_tif.pgm) &&
		ok "-Eq .png and -Ep .tif hold the plan's pixels" || bad "the .png or .tif pictures differ from the PGMs (or no oiiotool)"
	# The traced guide (-Eg, -Eo .exr) rendered: before, 165 MB at 1000 x 9600.
	rss s.exr -- -x 1000 -y 256 -Eg 8 -Eo s.exr
	small_rc=$rc small=$kb
	rss t.exr -- -x 1000 -y 9600 -Eg 8 -Eo t.exr
	if [ $small_rc -eq 0 ] && [ $rc -eq 0 ] && [ $((kb - small)) -lt 15000 ] && [ -s t.exr ]; then
		ok "-Eo .exr at 1000 x 9600: $(((kb - small) / 1024)) MB more than at 1000 x 256"
	else
		bad "-Eo .exr: rc $small_rc/$rc, $small/$kb KB resident: $(tail -n 1 run.err)"
	fi
else
	echo "skip the OpenImageIO outputs: no OpenImageIO module to write .png"
fi
exit $fail
