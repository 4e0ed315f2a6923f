#!/bin/bash
# selective_stream_input.sh: what the -E modes read or make besides the plan streams too: the
# ambient anchors' values (-ab 1 -Ea), the traced guide (-Eg, and -Eo writing it), and guides in
# the formats that were read whole (ASCII PGM, a Radiance picture stored in columns, PNG, tiled
# TIFF and OpenEXR through OpenImageIO). Each runs on a tall picture under an address-space limit
# set here (ulimit -v) that the whole-picture versions exceed (anchors: 88 bytes a cell, 141 MB at
# -Ea 4 here; the traced grid and guide, 14 bytes a pixel; a guide read whole, 8-16 bytes a pixel)
# and must give the bytes of the same guide in a format read in bands, or of the whole plan. A bad
# guide is refused before the scene is read, in one line.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
# glibc reserves 64 MB of address space for each thread's malloc arena, which ulimit -v counts:
# with one arena the limit measures what is used.
export MALLOC_ARENA_MAX=1
limit=60000       # KB: qsrpict itself takes about 25 MB of address space here
oiio_limit=1500000 # KB: OpenImageIO's libraries alone take some 450 MB, and vary with the machine
run_limited() { # LIMIT OUT ARGS...: qsrpict under the limit, its picture to OUT; sets rc, rss (KB)
	local l=$1 o=$2; shift 2
	rm -f "$o"
	local r
	r=$( (ulimit -v "$l"; exec python3 -c 'import resource, subprocess, sys
r = subprocess.call(sys.argv[1:])
print(r, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$q" -vf cornell.vf -pa 0 -n 2 -w- "$@" -o "$o" cornell.rad) 2> run.err)
	rc=${r% *} rss=${r#* }
}
same_body() { cmp -s <(body "$1") <(body "$2"); }

# --- the anchors' values at -ab 1: every -Ea 4 cell of 1000 x 25600 pixels (141 MB of them, most
# empty: an empty guide, leaves of 64) spilled to a temporary file once its rows are done
amb="-ab 1 -aa 0.3 -ad 16 -as 0 -Ex 64 -Ea 4"
for h in 256 25600; do
	printf 'P5\n1000 %d\n255\n' $h > empty$h.pgm && truncate -s $((19 + 1000 * h)) empty$h.pgm
done
run_limited $limit tall.hdr -x 1000 -y 25600 -E empty25600.pgm $amb
n=$(hval tall.hdr SAMPLED_PIXELS)
[ $rc -eq 0 ] && [ "$n" = 6400 ] && ok "-ab 1 -Ea 4 at 1000x25600 under $limit KB: $n samples" ||
	bad "-ab 1 -Ea 4 at 1000x25600: rc $rc, $n samples: $(tail -n 1 run.err)"
# A small picture: the same bytes with its -Ep picture drawn and without.
"$q" -vf cornell.vf -pa 0 -n 2 -w- -x 1000 -y 256 -E empty256.pgm $amb cornell.rad > small_stream.hdr 2> /dev/null
"$q" -vf cornell.vf -pa 0 -n 2 -w- -x 1000 -y 256 -E empty256.pgm $amb -Ep small_samples.pgm cornell.rad > small_whole.hdr 2> /dev/null
[ -s small_stream.hdr ] && same_body small_stream.hdr small_whole.hdr && ok "-ab 1 -Ea 4 at 1000x256: the same with -Ep" ||
	bad "-ab 1 -Ea 4 at 1000x256: -Ep changes the picture"

# --- the traced guide: 600 x 24000 pixels (200 MB of grid and guide whole); -Eo writes it as it is
# made (PFM: its floats as they are), and the picture from that file is the -Eg picture
run_limited $limit traced.hdr -x 600 -y 24000 -Eg 4 -Ex 64 -Eo traced.pfm
[ $rc -eq 0 ] && [ "$(stat -c %s traced.pfm 2> /dev/null || echo 0)" -gt $((600 * 24000 * 4)) ] &&
	ok "-Eg 4 -Eo at 600x24000 under $limit KB" || bad "-Eg 4 -Eo at 600x24000: rc $rc: $(tail -n 1 run.err)"
run_limited $limit from_file.hdr -x 600 -y 24000 -E traced.pfm -Ex 64
[ $rc -eq 0 ] && same_body traced.hdr from_file.hdr && ok "-Eg 4: the picture of its -Eo guide, byte for byte" ||
	bad "-Eg 4 and its -Eo guide: rc $rc, pictures differ"
rm -f traced.pfm traced.hdr from_file.hdr

# --- guides in other formats: a line every 128 rows and posts every 128 columns, 500 x 25600
cat > guides.py << 'EOF'
import math, sys
W, H = int(sys.argv[1]), int(sys.argv[2])
line, zero = b'\xff' * W, bytes(W)
posts = bytes(255 if x % 128 == 0 else 0 for x in range(W))
rows = [line] + [posts] * 63 + [zero] * 64
px = lambda r: rows[r % 128]
with open('g.pgm', 'wb') as f:
    f.write(b'P5\n%d %d\n255\n' % (W, H))
    for r in range(H): f.write(px(r))
with open('g_ascii.pgm', 'w') as f:
    f.write('P2\n# an ASCII PGM\n%d %d\n255\n' % (W, H))
    for r in range(H): f.write(' '.join(map(str, px(r))) + '\n')
def rgbe(v):  # grey v / 255 as Radiance's RGBE bytes
    if v == 0: return bytes(4)
    m, e = math.frexp(v / 255.0)
    return bytes([int(m * 256)] * 3 + [e + 128])
val = [rgbe(v) for v in range(256)]
with open('g_cols.hdr', 'wb') as f:  # scanlines are columns, from the left, each bottom up
    f.write(b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+X %d +Y %d\n' % (W, H))
    for x in range(W):
        f.write(b''.join(val[px(r)[x]] for r in range(H - 1, -1, -1)))
EOF
python3 guides.py 500 25600 || bad "guides not made"
"$q" -vf cornell.vf -pa 0 -n 2 -w- -x 500 -y 25600 -E g.pgm -Ex 64 cornell.rad > ref.hdr 2> /dev/null
for g in g_ascii.pgm g_cols.hdr; do
	run_limited $limit out.hdr -x 500 -y 25600 -E "$g" -Ex 64
	[ $rc -eq 0 ] && [ -s ref.hdr ] && same_body ref.hdr out.hdr && ok "$g at 500x25600 under $limit KB: the binary PGM's picture" ||
		bad "$g at 500x25600 under $limit KB: rc $rc: $(tail -n 1 run.err)"
done
# Through OpenImageIO, whose libraries' address space dwarfs a guide's: the resident memory of the
# tall picture against a small one's (rows 0-255: the pattern's first two repeats). Read whole,
# 12.8 million pixels took some 100 MB more.
if command -v oiiotool > /dev/null; then
	head -c $((19 + 500 * 256)) g.pgm | sed '2s/^500 25600$/500 256/' > g_small.pgm
	for f in png:"" tif:"--tile 64 64" exr:"-d half"; do
		e=${f%%:*}
		oiiotool g.pgm ${f#*:} -o g.$e && oiiotool g_small.pgm ${f#*:} -o g_small.$e || bad "oiiotool: no $e"
		run_limited $oiio_limit small.hdr -x 500 -y 256 -E g_small.$e -Ex 64
		small_rc=$rc small_rss=$rss
		run_limited $oiio_limit out.hdr -x 500 -y 25600 -E g.$e -Ex 64
		if [ $small_rc -eq 0 ] && [ $rc -eq 0 ] && same_body ref.hdr out.hdr && [ $((rss - small_rss)) -lt 30000 ]; then
			ok "g.$e at 500x25600: the binary PGM's picture, $(((rss - small_rss) / 1024)) MB more than at 500x256"
		else
			bad "g.$e at 500x25600: rc $small_rc/$rc, $small_rss/$rss KB resident: $(tail -n 1 run.err)"
		fi
	done
else
	echo "skip PNG, TIFF and EXR guides: no oiiotool to make them"
fi
rm -f g.pgm g_ascii.pgm g_cols.hdr g.png g.tif g.exr g_small.* ref.hdr out.hdr small.hdr

# --- a bad guide is refused before the scene (here one that cannot be read) is read
printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey polygon p 0 0 12 oops\n' > broken.rad
pgm 64 32 0 > small.pgm
printf 'P2\n64 32\n255\n1 2 3\n' > short_ascii.pgm
{ printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+X 64 -Y 32\n'; head -c 2000 /dev/zero; } > short_cols.hdr
{ printf 'P5\n64 32\n255\n'; head -c 100 /dev/zero; } > short.pgm
{ printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 64\n'; head -c 3000 /dev/zero; } > short_rows.hdr
echo "not a picture" > words.png
for c in "small.pgm|small.pgm: guide is 64x32, picture is 64x64" \
	"short_ascii.pgm|short_ascii.pgm: bad PNM file (truncated)" \
	"short_cols.hdr|short_cols.hdr: truncated picture: 15 of 64 scanlines" \
	"short.pgm|short.pgm: bad PNM file (truncated)" \
	"short_rows.hdr|short_rows.hdr: truncated picture: 11 of 64 scanlines"; do
	expect 1 "qsrpict: fatal - ${c#*|}" "$q" -vf cornell.vf -x 64 -y 64 -pa 0 -w- -E "${c%%|*}" broken.rad
done
"$q" -vf cornell.vf -x 64 -y 64 -pa 0 -w- -E words.png broken.rad > out.hdr 2> err.txt
[ $? -eq 1 ] && grep -q '^qsrpict: fatal - words.png: cannot read guide' err.txt && [ "$(wc -l < err.txt)" -eq 1 ] &&
	ok "words.png: refused as a guide before the scene" || bad "words.png: $(cat err.txt)"
exit $fail
