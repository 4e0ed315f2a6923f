#!/bin/bash
# stock.sh: qsrpict beside stock rpict on every scene we have, timed in one run (A B A B, median).
#
#   STOCK_RADIANCE=/path/to/radiance/bin bash bench/stock.sh [qsr-bin]
#
# For each scene (scenes/, ../shared/reference/) and setting (-ab 0 and -ab 1 at 512x512, -ab 2 at
# 256x256; -pj 0 -ps 1, every other option rpict's default) it prints both programs' median wall
# and CPU time, their ratios, both programs' error against a converged picture (made once by
# qsrpict with a tight cache and cached in $QSR_BENCH_CACHE), and both peak memories. Stock reads
# an octree made here by its own oconv (untimed); qsrpict reads the scene files, as users run it.
# Environment: REPEAT (runs per program, default 3), SCENES (names to keep), SETTINGS (ab0 ab1 ab2),
# QSR_THREADS (default: all cores), NO_ERRORS (set: no converged pictures, times and memory only), CONVERGED_OPTS (the converged pictures' options), SHARED (default: ../shared beside the repository), STOCK_RAYPATH
# (stock's library folder with rayinit.cal; default: lib beside STOCK_RADIANCE, else SHARED/radiance-lib).
set -eu
if [ -z "${STOCK_RADIANCE:-}" ]; then
	echo "stock.sh: skipped - set STOCK_RADIANCE to a stock Radiance bin folder (rpict, oconv)" >&2
	exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$top/build/bin}" && pwd)
stock=$(cd "$STOCK_RADIANCE" && pwd)
shared=${SHARED:-$top/../shared}
repeat=${REPEAT:-3}
threads=${QSR_THREADS:-$(nproc)}
cache=${QSR_BENCH_CACHE:-$top/build/bench-cache}
settings=${SETTINGS:-ab0 ab1 ab2}
# stock's library folder (rayinit.cal): STOCK_RAYPATH, else the install's lib beside bin, else shared's copy
stocklib=${STOCK_RAYPATH:-}
[ -z "$stocklib" ] && for d in "$stock/../lib" "$stock/../lib/ray" "$shared/radiance-lib"; do
	[ -f "$d/rayinit.cal" ] && { stocklib=$(cd "$d" && pwd); break; }
done
export RAYPATH=.:$stocklib
mkdir -p "$cache"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for t in rpict oconv; do
	[ -x "$stock/$t" ] || { echo "stock.sh: fatal - $stock/$t not found" >&2; exit 1; }
done

# name dir scene view
scenes="cornell:$top/scenes/cornell:cornell.rad:cornell.vf
room:$top/scenes/room:room.rad:room.vf"
for s in box_plastic curved indirect sources transparent xform_alias; do
	[ -f "$shared/reference/$s.rad" ] && scenes="$scenes
$s:$shared/reference:$s.rad:$s.vf"
done

setting_opts() { # setting -> "res options"
	case $1 in
	ab0) echo "512 -ab 0" ;;
	ab1) echo "512 -ab 1" ;;
	ab2) echo "256 -ab 2" ;;
	esac
}
# The converged picture: same bounces, a cache four times as dense and 8x the hemisphere samples.
# This takes long (scenes/room 512 -ab 1: hours on 2 cores): make the cache once on an idle machine.
converged_opts=${CONVERGED_OPTS:-"-aa 0.03 -ar 2048 -ad 4096 -as 2048 -lw 1e-5 -ds 0.05 -dt 0 -st 0.01"}

measure() { # out-file command... -> prints "wall cpu maxrss_kb"
	local out=$1; shift
	rm -f "$out"
	/usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$@" > "$out" 2> "$tmp/err" || {
		echo "stock.sh: fatal - command failed: $* ($(tail -1 "$tmp/err"))" >&2; return 1; }
	awk '{printf "%s %.3f %s\n", $1, $2 + $3, $4}' "$tmp/time"
}
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR + 1) / 2)]}'; }
errors() { # converged picture -> "mean% rrms%" (mean of the channels' relative mean differences)
	"$bin/pcompare" "$1" "$2" | awk '/^mean diff/ {gsub("%", ""); m = ($3 + $4 + $5) / 3}
		/^rrms/ {r = $2} END {printf "%+.2f %.2f\n", m, 100 * r}'
}

printf '%-12s %-5s %8s %8s %6s %6s %15s %15s %7s %7s  %s\n' scene set stock_s qsr_s wall cpu \
	"stock err m/r%" "qsr err m/r%" stockMB qsrMB goal
for line in $scenes; do
	IFS=: read -r name dir scene view <<< "$line"
	[ -n "${SCENES:-}" ] && ! echo " $SCENES " | grep -q " $name " && continue
	( cd "$dir" && PATH="$stock:$bin:$PATH" "$stock/oconv" -f "$scene" > "$tmp/$name.oct" ) ||
		{ echo "stock.sh: fatal - oconv failed on $dir/$scene" >&2; exit 1; }
	for set in $settings; do
		read -r res opts <<< "$(setting_opts "$set")"
		common="-vf $view -x $res -y $res -pj 0 -ps 1 $opts"
		conv="$cache/${name}_${set}_$res.hdr"
		# the shared converged one-bounce Cornell box (-aa 0 -ad 2048), where it is the same setting
		[ "$name.$set" = cornell.ab1 ] && [ -s "$shared/reference/cornell/cornell_512_ab1_pj0_converged_qsr.hdr" ] &&
			conv=$shared/reference/cornell/cornell_512_ab1_pj0_converged_qsr.hdr
		if [ -n "${NO_ERRORS:-}" ]; then
			conv=
		elif [ ! -s "$conv" ]; then
			( cd "$dir" && "$bin/qsrpict" $common $converged_opts -n "$threads" -w- "$scene" > "$conv.tmp" ) &&
				mv "$conv.tmp" "$conv"
		fi
		: > "$tmp/sw"; : > "$tmp/sc"; : > "$tmp/qw"; : > "$tmp/qc"
		for i in $(seq "$repeat"); do
			(cd "$dir" && measure "$tmp/s.hdr" "$stock/rpict" $common -w "$tmp/$name.oct") > "$tmp/m" || exit 1
			read -r w c ms < "$tmp/m"
			echo "$w" >> "$tmp/sw"; echo "$c" >> "$tmp/sc"
			(cd "$dir" && measure "$tmp/q.hdr" "$bin/qsrpict" $common -n "$threads" -w- "$scene") > "$tmp/m" || exit 1
			read -r w c mq < "$tmp/m"
			echo "$w" >> "$tmp/qw"; echo "$c" >> "$tmp/qc"
		done
		sw=$(median < "$tmp/sw"); sc=$(median < "$tmp/sc"); qw=$(median < "$tmp/qw"); qc=$(median < "$tmp/qc")
		sm=0 sr=0 qm=0 qr=0
		if [ -n "$conv" ]; then
			read -r sm sr <<< "$(errors "$conv" "$tmp/s.hdr")"
			read -r qm qr <<< "$(errors "$conv" "$tmp/q.hdr")"
		fi
		awk -v n="$name" -v s="$set" -v sw="$sw" -v sc="$sc" -v qw="$qw" -v qc="$qc" -v sm="$sm" -v sr="$sr" \
			-v qm="$qm" -v qr="$qr" -v ms="$ms" -v mq="$mq" -v noerr="${NO_ERRORS:-}" 'BEGIN {
			wr = qw / sw; cr = qc / (sc > 0 ? sc : 1e-3)
			am = qm < 0 ? -qm : qm; bm = sm < 0 ? -sm : sm
			ok = (wr <= 0.4 && cr <= 0.8 && am <= bm + 1 && qr <= 1.1 * sr) ? "met" : "no"
			if (noerr) ok = (wr <= 0.4 && cr <= 0.8) ? "time met, error not measured" : "no"
			printf "%-12s %-5s %8.3f %8.3f %6.2f %6.2f %7.2f/%-7.2f %7.2f/%-7.2f %7.1f %7.1f  %s\n",
				n, s, sw, qw, wr, cr, sm, sr, qm, qr, ms / 1024, mq / 1024, ok }'
	done
done
echo "(wall, cpu: qsrpict -n $threads over stock rpict; err: mean difference and per-pixel relative RMS against"
echo " the converged picture, in %; goal: wall <= 0.4, cpu <= 0.8, |mean| <= stock's + 1, rRMS <= 1.1x stock's)"
