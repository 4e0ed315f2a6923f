#!/bin/bash
# farm_tiles.sh: qsrpict -pr / -pT tiles are byte for byte the whole render's pixels (-ps 4 and
# -ps 3 with -pt 0.1 and 0.2, where a grid cell above a tile's top edge splits and the one below
# does not, so the tile must know what the band above traced; -ps 1; -ab 1 with -aa 0), qsrmerge
# assembles them into the one-process picture, and refuses, writing nothing, a missing,
# doubled, overlapping, foreign, resized, truncated or untiled picture.
. "$(dirname "$0")/lib/qsrpict_test.sh"
m="$bin/qsrmerge"

# Tiles of an uneven partition (edges off the chunks and bands), merged, against one render.
partition() { # name, then qsrpict options
	local name=$1; shift
	"$q" "$@" -o "$name.one.hdr" cornell.rad 2>/dev/null
	local k=0 r
	for r in "0 0 50 36" "50 0 96 36" "0 36 29 96" "29 36 96 60" "29 60 96 96"; do
		# shellcheck disable=SC2086
		"$q" "$@" -pr $r -o "$name.t$k.hdr" cornell.rad 2>/dev/null
		k=$((k + 1))
	done
	if "$m" -o "$name.hdr" "$name".t?.hdr && cmp -s <(body "$name.one.hdr") <(body "$name.hdr"); then
		ok "$name: 5 uneven tiles merged are the one render's bytes"
	else
		bad "$name: merged tiles differ from the one render"
	fi
}
partition ps4 -vf cornell.vf -x 96 -y 96 -ps 4 -pt 0.1
partition ps3 -vf cornell.vf -x 96 -y 96 -ps 3 -pt 0.2
partition ps1 -vf cornell.vf -x 96 -y 96 -ps 1
partition ab1_aa0 -vf cornell.vf -x 96 -y 96 -ab 1 -aa 0 -ad 32

# The merged header: one picture's (no QSR_TILE=, no -pr), the tiles' VIEW=, the merge appended.
h=$(hdr ps4.hdr)
if ! grep -q QSR_TILE <<<"$h" && ! grep -q -- -pr <<<"$h" && grep -q "^qsrmerge -o ps4.hdr" <<<"$h" &&
	[ "$(hval ps4.hdr VIEW)" = "$(hval ps4.one.hdr VIEW)" ] && [ "$(hval ps4.t0.hdr QSR_TILE)" = "0 0 50 36 96 96" ]; then
	ok "merged header: the render's lines, no tile lines, the merge's command"
else
	bad "merged header: $h"
fi

# -pT: a grid with edges on the chunks; 16 tiles cover the picture once.
o=(-vf cornell.vf -x 128 -y 128 -w-)
for i in $(seq 0 15); do "$q" "${o[@]}" -pT 4 4 "$i" -o "g$i.hdr" cornell.rad; done
"$q" "${o[@]}" cornell.rad >one_g.hdr
if "$m" -o g.hdr $(printf 'g%d.hdr ' $(seq 0 15)) 2>err.txt && cmp -s <(body one_g.hdr) <(body g.hdr); then ok "-pT 4 4 i: 16 tiles merge to the one render"; else bad "-pT grid: $(cat err.txt)"; fi
[ "$(hval g5.hdr QSR_TILE)" = "32 32 64 64 128 128" ] && ok "-pT 4 4 5 is 32 32 64 64" || bad "-pT 4 4 5: $(hval g5.hdr QSR_TILE)"

# The merge's refusals: one line, exit 1, no output file.
merge_refuses() { # message, then tiles
	local msg=$1; shift
	rm -f out.hdr
	"$m" -o out.hdr "$@" 2>err.txt
	local rc=$? got
	got=$(cat err.txt)
	if [ $rc -eq 1 ] && [ "$got" = "$msg" ] && [ ! -e out.hdr ]; then ok "$msg"; else bad "qsrmerge $* -> rc $rc, '$got' (want '$msg')"; fi
}
for i in 0 1 2 3; do "$q" "${o[@]}" -x 64 -y 64 -pT 2 2 $i -o "t$i.hdr" cornell.rad; done
"$q" "${o[@]}" -x 64 -y 64 -vp 278 273 -700 -pT 2 2 1 -o view1.hdr cornell.rad
"$q" "${o[@]}" -x 64 -y 64 -ab 1 -aa 0 -ad 16 -pT 2 2 1 -o ab1.hdr cornell.rad
"$q" "${o[@]}" -x 32 -y 32 -pT 2 2 1 -o small1.hdr cornell.rad
"$q" "${o[@]}" -x 64 -y 64 -pr 10 0 64 32 -o over1.hdr cornell.rad
size=$(stat -c %s t3.hdr)
head -c $((size - 200)) t3.hdr >cut3.hdr
merge_refuses "qsrmerge: fatal - a tile is missing: pixel (32, 32) of the 64x64 picture is in none of the 3 tiles (1024 pixels in none)" t0.hdr t1.hdr t2.hdr
merge_refuses "qsrmerge: fatal - t1.hdr: given twice (32 0 64 32 twice)" t0.hdr t1.hdr t2.hdr t3.hdr t1.hdr
cp t1.hdr copy1.hdr
merge_refuses "qsrmerge: fatal - copy1.hdr: the same tile as t1.hdr (32 0 64 32 twice)" t0.hdr t1.hdr t2.hdr t3.hdr copy1.hdr
merge_refuses "qsrmerge: fatal - over1.hdr: tile 10 0 64 32 overlaps t0.hdr's 0 0 32 32" t0.hdr over1.hdr t2.hdr t3.hdr
merge_refuses "qsrmerge: fatal - small1.hdr: a tile of a 32x32 picture, t0.hdr of a 64x64 one" t0.hdr small1.hdr t2.hdr t3.hdr
cmd0="qsrpict -vf cornell.vf -x 128 -y 128 -w- -x 64 -y 64"
merge_refuses "qsrmerge: fatal - view1.hdr: not a tile of the same render as t0.hdr: header line \"$cmd0 -vp 278 273 -700\" where t0.hdr has \"$cmd0\"" t0.hdr view1.hdr t2.hdr t3.hdr
rm -f out.hdr
"$m" -o out.hdr t0.hdr t1.hdr t2.hdr cut3.hdr 2>err.txt
if [ $? -eq 1 ] && grep -qx "qsrmerge: fatal - cut3.hdr: truncated picture: [0-9]* of 32 scanlines" err.txt && [ ! -e out.hdr ]; then
	ok "a truncated tile: its scanline count, nothing written"
else
	bad "truncated tile: $(cat err.txt)"
fi
merge_refuses "qsrmerge: fatal - one_g.hdr: no QSR_TILE= line: not a tile of qsrpict -pr" one_g.hdr
cp t0.hdr keep0.hdr
expect 1 "qsrmerge: fatal - output file \"t0.hdr\" exists (qsrmerge never overwrites)" "$m" -o t0.hdr t0.hdr t1.hdr t2.hdr t3.hdr
cmp -s t0.hdr keep0.hdr && ok "an existing output is left as it was" || bad "qsrmerge overwrote t0.hdr"
# -ab 1 differs from -ab 0 in the command line: another render.
rm -f out.hdr
"$m" -o out.hdr t0.hdr ab1.hdr t2.hdr t3.hdr 2>err.txt
grep -q "ab1.hdr: not a tile of the same render as t0.hdr" err.txt && [ ! -e out.hdr ] && ok "a tile of other options is refused" || bad "other options: $(cat err.txt)"
# To standard output, the same bytes as to a file.
"$m" t0.hdr t1.hdr t2.hdr t3.hdr >stdout.hdr && "$m" -o file.hdr t0.hdr t1.hdr t2.hdr t3.hdr &&
	cmp -s <(body stdout.hdr) <(body file.hdr) && ok "qsrmerge to standard output" || bad "qsrmerge to standard output"

# qsrpict's own checks of the tile options.
expect 1 "qsrpict: fatal - -pr: tile 0 0 65 10 is not a rectangle inside the 64x64 picture (x0 y0 x1 y1: columns x0..x1-1, rows y0..y1-1 from the top)" \
	"$q" -vf cornell.vf -x 64 -y 64 -pr 0 0 65 10 cornell.rad
expect 1 "qsrpict: fatal - option -pr needs x0 y0 x1 y1 with x0 < x1 and y0 < y1 (columns x0..x1-1, rows y0..y1-1 from the top)" \
	"$q" -vf cornell.vf -x 64 -y 64 -pr 5 5 5 6 cornell.rad
expect 1 "qsrpict: fatal - option -pT 2 2: tile 4 of 4 (tiles count from 0)" "$q" -vf cornell.vf -x 64 -y 64 -pT 2 2 4 cornell.rad
expect 1 "qsrpict: fatal - -pT: a 200x2 grid of tiles over a 64x64 picture (at most one tile a pixel)" \
	"$q" -vf cornell.vf -x 64 -y 64 -pT 200 2 0 cornell.rad
expect 1 "qsrpict: fatal - -pr and -pT both give the tile: give one of them" "$q" -vf cornell.vf -pr 0 0 1 1 -pT 2 2 0 cornell.rad

# qsrfarm's own checks, before any task is submitted.
f="$bin/qsrfarm"
expect 1 'qsrfarm: fatal - bad grid "4" for -tiles (CxR, such as 4x4)' "$f" -tiles 4 -o farm.hdr -- -vf cornell.vf cornell.rad
expect 1 'qsrfarm: fatal - output file "t0.hdr" exists (qsrfarm never overwrites)' "$f" -o t0.hdr -- -vf cornell.vf cornell.rad
expect 1 'qsrfarm: fatal - qsrpict option -pr: qsrfarm gives each task its own tile and output' \
	"$f" -engine parallel -o farm.hdr -- -vf cornell.vf -pr 0 0 8 8 cornell.rad
expect 1 'qsrfarm: fatal - bad engine "pbs" (slurm or parallel)' "$f" -engine pbs -o farm.hdr -- -vf cornell.vf cornell.rad
expect 1 'qsrfarm: fatal - no output picture (-o picture.hdr)' "$f" -engine parallel -- -vf cornell.vf cornell.rad
expect 1 'qsrfarm: fatal - -exact needs an ambient file the tiles share (-af file) with -ab 1' \
	"$f" -engine parallel -exact -o farm.hdr -- -vf cornell.vf -ab 1 cornell.rad
expect 1 'qsrfarm: fatal - -exact with the quadtree'"'"'s ambient anchors (-Ea 16): a tile chooses its own; give -Ea 0' \
	"$f" -engine parallel -exact -o farm.hdr -- -vf cornell.vf -ab 1 -af x.amb -E g.pgm cornell.rad
[ ! -e farm.hdr ] && ! ls farm.hdr.farm-* >/dev/null 2>&1 && ok "qsrfarm: nothing made on bad usage" || bad "qsrfarm left files on bad usage"
exit $fail
