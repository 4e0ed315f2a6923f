#!/bin/bash
# selective.sh: the paper's selective pipeline against full rendering, side by side in one run, on
# the Cornell box at 512x512: full mode (-ps 1), the quadtree (snapshot + qsrpict -E + nconv, the
# paper's -M nc and the edge-aware -M ea -e on the same edge map), the quadtree refined by -Ed 0.1,
# the quadtree with the cache at every sample (-Ea 0; the default anchors are -Ea 16), srpict's
# adaptive mode (snapshot + qsrpict -Em adaptive), the quadtree sampled at its leaves' corners
# (snapshot + qsrpict -Em corners -Ex 8 -En 2 -Ed 0.1) and rpict's -ps 4, at -ab 0 and -ab 1. Prints each stage's time (best of the repeats), the speed-ups,
# samples, ambient records, the split of qsrpict's time, and the error against the full picture.
#   bench/selective.sh [-r repeats] [-n threads] [-x size] [-b bindir] [-a "ab values"]
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${QSR_BIN:-$src/build/bin}
reps=3 threads=$(nproc) size=512 abs="0 1"
while getopts "r:n:x:b:a:" opt; do
	case $opt in
	r) reps=$OPTARG ;; n) threads=$OPTARG ;; x) size=$OPTARG ;; b) bin=$OPTARG ;; a) abs=$OPTARG ;;
	*) echo "usage: $0 [-r repeats] [-n threads] [-x size] [-b bindir] [-a \"0 1\"]" >&2; exit 1 ;;
	esac
done
[ -x "$bin/qsrpict" ] || { echo "selective.sh: no $bin/qsrpict (build first, or give -b bindir)" >&2; exit 1; }
have() { [ -x "$bin/$1" ]; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$src/tests/data/reference/cornell/cornell.rad" "$src/tests/data/reference/cornell/cornell.vf" "$tmp/"
cd "$tmp"
V="-vf cornell.vf -x $size -y $size -w- -n $threads"

# run NAME command...: runs it $reps times (output files removed in between), keeps the best wall
# time in NAME.wall and its CPU time in NAME.cpu, the last run's stderr in NAME.err.
run() {
	local name=$1; shift
	local best=
	for ((i = 0; i < reps; ++i)); do
		rm -f "$name".hdr "$name".pgm
		/usr/bin/time -f "%e %U %S" -o "$name".time "$@" 2> "$name".err
		read -r w u s < "$name".time
		if [ -z "$best" ] || awk -v a="$w" -v b="$best" 'BEGIN { exit !(a < b) }'; then
			best=$w
			awk -v u="$u" -v s="$s" 'BEGIN { printf "%.3f\n", u + s }' > "$name".cpu
		fi
	done
	echo "$best" > "$name".wall
}
val() { cat "$1" 2>/dev/null || echo 0; }
add() { awk 'BEGIN { s = 0; for (i = 1; i < ARGC; ++i) s += ARGV[i]; printf "%.3f", s }' "$@"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.1fx", a / b; else printf "-" }'; }
hval() { sed '/^$/q' "$1" | sed -n "s/^$2= *//p" | tail -n 1; }

echo "Cornell box ${size}x${size}, $threads threads, best wall time of $reps runs (seconds), $(uname -n)"
tools="qsrpict"
have snapshot && tools="snapshot + $tools" || echo "(no snapshot in $bin: its time is left out and a stand-in guide is used)"
have nconv && tools="$tools + nconv" || echo "(no nconv in $bin: the sparse pictures are not reconstructed)"
echo "measured stages: $tools"

# The guide: snapshot's edge map (PGM: qsrpict reads it without loading OpenImageIO).
have snapshot || { echo "selective.sh: no $bin/snapshot to make the edge map (build with -DQSR_SNAPSHOT=ON)" >&2; exit 1; }
run snap "$bin/snapshot" $V -E snap.pgm cornell.rad
cp snap.pgm guide.pgm

for ab in $abs; do
	A="-ab $ab"
	echo
	echo "== -ab $ab =="
	run full "$bin/qsrpict" $V $A -ps 1 -t 1000 -o full.hdr cornell.rad
	run qt "$bin/qsrpict" $V $A -E guide.pgm -t 1000 -o qt.hdr cornell.rad
	run qt0 "$bin/qsrpict" $V $A -E guide.pgm -Ea 0 -t 1000 -o qt0.hdr cornell.rad
	run qtd "$bin/qsrpict" $V $A -E guide.pgm -Ed 0.1 -t 1000 -o qtd.hdr cornell.rad
	run ad "$bin/qsrpict" $V $A -E guide.pgm -Em adaptive -t 1000 -o ad.hdr cornell.rad
	run cq "$bin/qsrpict" $V $A -E guide.pgm -Em corners -Ex 8 -En 2 -Ed 0.1 -t 1000 -o cq.hdr cornell.rad
	run ps4 "$bin/qsrpict" $V $A -ps 4 -t 1000 -o ps4.hdr cornell.rad
	if have nconv; then
		# The paper's normalized convolution, and the edge-aware one guided by the same edge map.
		run nc "$bin/nconv" -n "$threads" -o nc.hdr qt.hdr
		run ea "$bin/nconv" -n "$threads" -M ea -e guide.pgm -o ea.hdr qt.hdr
		cp nc.hdr qt_nc.hdr
		cp ea.hdr qt_ea.hdr
		"$bin/nconv" -n "$threads" -M ea -e guide.pgm qt0.hdr > qt0_ea.hdr 2> /dev/null
		"$bin/nconv" -n "$threads" -M ea -e guide.pgm qtd.hdr > qtd_ea.hdr 2> /dev/null
	fi
	printf "%-24s %8s %8s %8s %8s %9s %9s %9s %9s %8s %7s\n" mode snapshot qsrpict nconv total "total-cpu" \
		"qsrpict-x" "whole-x" "cpu-x" samples records
	fw=$(val full.wall) fc=$(val full.cpu)
	row() { # name label has_snapshot nconv-run (nc, ea or 0)
		local s=0 n=0 sc=0 nc=0 q qc; q=$(val "$1".wall) qc=$(val "$1".cpu)
		[ "$3" = 1 ] && s=$(val snap.wall) sc=$(val snap.cpu)
		[ "$4" != 0 ] && have nconv && n=$(val "$4".wall) nc=$(val "$4".cpu)
		local tot totc; tot=$(add "$s" "$q" "$n") totc=$(add "$sc" "$qc" "$nc")
		# The share traced: the sparse picture's header, else RENDER_STATS= (corners), else -t's -ps line.
		local frac; frac=$(hval "$1".hdr SAMPLED_FRACTION)
		[ -n "$frac" ] || frac=$(hval "$1".hdr RENDER_STATS | sed -n 's/.*(\([0-9.]*\)% of pixels).*/\1/p' | awk '{ print $1 / 100 }')
		[ -n "$frac" ] || frac=$(sed -n 's/^qsrpict: -ps [0-9]*: .*(\([0-9.]*\)% of pixels).*/\1/p' "$1".err | awk '{ print $1 / 100 }')
		[ -n "$frac" ] || frac=1
		local rec; rec=$(sed -n 's/^qsrpict: ambient: \([0-9]*\) records.*/\1/p' "$1".err); [ -n "$rec" ] || rec=-
		printf "%-24s %8s %8s %8s %8s %9s %9s %9s %9s %7.2f%% %7s\n" "$2" "$([ "$3" = 1 ] && echo "$s" || echo -)" "$q" \
			"$([ "$4" != 0 ] && have nconv && echo "$n" || echo -)" "$tot" "$totc" "$(ratio "$fw" "$q")" "$(ratio "$fw" "$tot")" \
			"$(ratio "$fc" "$totc")" "$(awk -v f="$frac" 'BEGIN { print 100 * f }')" "$rec"
	}
	row full "full (-ps 1)" 0 0
	row qt "quadtree + nc" 1 nc
	row qt "quadtree + ea" 1 ea
	row qtd "quadtree -Ed 0.1 + ea" 1 ea
	row qt0 "quadtree -Ea 0 + ea" 1 ea
	row ad "adaptive (srpict)" 1 0
	row cq "corners -Ex 8 -En 2 -Ed 0.1" 1 0
	row ps4 "rpict -ps 4" 0 0
	echo "(seconds; snapshot, qsrpict, nconv: wall time of each stage run alone; total: their sum;"
	echo " qsrpict-x and whole-x: full mode's wall time over qsrpict's and over the total; cpu-x: the same in CPU time)"
	echo "where qsrpict's time went (-t; thread-seconds of the render, CPU seconds of the process):"
	for m in full qt qtd qt0 ad cq ps4; do
		printf "  %-5s %s\n" "$m" "$(sed -n 's/^qsrpict: time //p' "$m".err)"
	done
	for m in full qt qtd qt0; do
		a=$(sed -n 's/^qsrpict: \(ambient: .*\)/\1/p' "$m".err)
		[ -n "$a" ] && printf "  %-5s %s\n" "$m" "$a"
	done
	if have imgcmp; then
		echo "error against the full picture (imgcmp: FLIP mean, Yee % of pixels):"
		list="ad.hdr cq.hdr ps4.hdr"
		have nconv && list="qt_nc.hdr qt_ea.hdr qtd_ea.hdr qt0_ea.hdr $list"
		"$bin/imgcmp" -n "$threads" full.hdr $list 2> /dev/null | awk 'NR > 3 { printf "  %-16s FLIP %s  Yee %s  RMSE %s\n", $1, $6, $9, $2 }'
	fi
done
