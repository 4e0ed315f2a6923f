#!/bin/bash
# farm_selective.sh: the selective modes tiled (qsrpict -pT/-pr with -E or -Eg): the quadtree's
# sparse tiles and the corners mode's tiles, merged by qsrmerge, are byte for byte the one-process
# picture at -ab 0 (4 and 16 tiles, a guide file and a traced guide), and so are the adaptive
# plan's and the full mode's; the merged sparse picture
# counts the whole picture's samples and nconv reconstructs it as it does the one-process one;
# what cannot be tiled yet is refused with one line, nothing written.
. "$(dirname "$0")/lib/qsrpict_test.sh"
m="$bin/qsrmerge"
V=(-vf cornell.vf -x 128 -y 128 -ab 0 -w-)
# A guide file: the traced guide written out (so both kinds of guide are tiled).
"$q" "${V[@]}" -Eg 4 -Eo guide.pgm -o guide_run.hdr cornell.rad || bad "qsrpict -Eo"

tiled() { # name cols rows, then the selective options
	local name=$1 c=$2 r=$3; shift 3
	"$q" "${V[@]}" "$@" -o "$name.one.hdr" cornell.rad || { bad "$name: the one render"; return; }
	local i tiles=()
	for ((i = 0; i < c * r; ++i)); do
		"$q" "${V[@]}" "$@" -pT "$c" "$r" "$i" -o "$name.t$i.hdr" cornell.rad || { bad "$name: tile $i"; return; }
		tiles+=("$name.t$i.hdr")
	done
	if "$m" -o "$name.hdr" "${tiles[@]}" 2>err.txt && cmp -s <(body "$name.one.hdr") <(body "$name.hdr"); then
		ok "$name: $((c * r)) tiles merged are the one render's bytes"
	else
		bad "$name: merged tiles differ from the one render ($(cat err.txt))"
	fi
}
tiled qt4 2 2 -E guide.pgm -Em quadtree -Ex 8
tiled qt16 4 4 -Eg 4 -Em quadtree -Ex 16 -En 2
tiled co4 2 2 -E guide.pgm -Em corners -Ex 8
tiled co16 4 4 -Eg 4 -Em corners -Ex 8 -Ed 0.1
# The adaptive plan fills a pixel from its cell's corners, which a tile traces round its edges too;
# the full mode is -ps 1's rays.
tiled ad4 2 2 -E guide.pgm -Em adaptive
tiled ad16 4 4 -Eg 4 -Em adaptive
tiled full4 2 2 -E guide.pgm -Em full
# Rectangles off the adaptive plan's 4-pixel grid (-pr).
"$q" "${V[@]}" -E guide.pgm -Em adaptive -o adpr.one.hdr cornell.rad
k=0 parts=()
for r in "0 0 61 37" "61 0 128 37" "0 37 128 128"; do
	# shellcheck disable=SC2086
	"$q" "${V[@]}" -E guide.pgm -Em adaptive -pr $r -o adpr.t$k.hdr cornell.rad || bad "adaptive -pr $r"
	parts+=(adpr.t$k.hdr) k=$((k + 1))
done
if "$m" -o adpr.hdr "${parts[@]}" 2>err.txt && cmp -s <(body adpr.one.hdr) <(body adpr.hdr); then
	ok "adaptive: 3 uneven -pr rectangles merged are the one render's bytes"
else
	bad "adaptive: uneven -pr rectangles differ from the one render ($(cat err.txt))"
fi

# The sparse merge's header: the whole picture's samples, summed over the tiles.
one=$(hval qt16.one.hdr SAMPLED_PIXELS) merged=$(hval qt16.hdr SAMPLED_PIXELS)
sum=0
for i in $(seq 0 15); do sum=$((sum + $(hval "qt16.t$i.hdr" SAMPLED_PIXELS))); done
if [ -n "$one" ] && [ "$one" = "$merged" ] && [ "$sum" = "$one" ] && [ "$one" -lt 16384 ] &&
	[ "$(hval qt16.hdr SAMPLED_FRACTION)" = "$(hval qt16.one.hdr SAMPLED_FRACTION)" ] &&
	[ "$(hval qt16.t0.hdr SAMPLED_PIXELS)" -lt "$one" ]; then
	ok "merged SAMPLED_PIXELS= $merged: the tiles' sum and the one render's"
else
	bad "SAMPLED_PIXELS: one $one, merged $merged, sum of tiles $sum"
fi
if [ -x "$bin/nconv" ]; then
	if "$bin/nconv" -o rec_one.hdr qt16.one.hdr 2>/dev/null && "$bin/nconv" -o rec_tiles.hdr qt16.hdr 2>/dev/null &&
		cmp -s <(body rec_one.hdr) <(body rec_tiles.hdr); then
		ok "nconv reconstructs the merged sparse tiles as the one sparse render"
	else
		bad "nconv on the merged sparse tiles differs"
	fi
fi
# A missing sparse tile is the merge's error, as for full tiles.
rm -f out.hdr
if ! "$m" -o out.hdr qt4.t0.hdr qt4.t1.hdr qt4.t2.hdr 2>err.txt && grep -q "a tile is missing" err.txt && [ ! -e out.hdr ]; then
	ok "a missing sparse tile: $(cat err.txt)"
else
	bad "missing sparse tile: $(cat err.txt)"
fi
# Tiles of one render only: a quadtree tile beside a corners one.
if ! "$m" -o out.hdr qt4.t0.hdr co4.t1.hdr qt4.t2.hdr qt4.t3.hdr 2>err.txt && grep -q "not a tile of the same render" err.txt; then
	ok "a corners tile among quadtree tiles is refused"
else
	bad "mixed modes: $(cat err.txt)"
fi

# qsrfarm with GNU parallel on the local host (":"): the quadtree's tiles, merged by the farm.
if command -v parallel >/dev/null; then
	if "$bin/qsrfarm" -engine parallel -tiles 2x2 -o farm.hdr -- "${V[@]}" -Eg 4 -Em quadtree -Ex 8 cornell.rad 2>err.txt &&
		"$q" "${V[@]}" -Eg 4 -Em quadtree -Ex 8 -o farm_one.hdr cornell.rad && cmp -s <(body farm_one.hdr) <(body farm.hdr); then
		ok "qsrfarm -engine parallel: a tiled quadtree render is the one render's bytes"
	else
		bad "qsrfarm selective: $(tail -n 2 err.txt)"
	fi
else
	echo "skipped: GNU parallel not installed (qsrfarm's selective tiles not run)"
fi

# Not tiled yet: one line each, nothing written.
expect 1 "qsrpict: fatal - -Ed on the quadtree traces the whole picture: not with a tile (-pr, -pT)" \
	"$q" "${V[@]}" -E guide.pgm -Em quadtree -Ed 0.1 -pT 2 2 0 cornell.rad
expect 1 "qsrpict: fatal - -Eq, -Ep and -Eo picture the whole plan: not with a tile (-pr, -pT)" \
	"$q" "${V[@]}" -E guide.pgm -Ep samples.pgm -pT 2 2 0 cornell.rad
[ ! -e samples.pgm ] && ok "no -Ep picture written" || bad "-Ep written for a refused tile"
exit $fail
