#!/bin/bash
# ambient.sh: the ambient calculation's speed, error and memory from one run (docs/ambient.md): the
# 512x512 Cornell box at rpict's defaults plus -ps 1, at -ab 1 and -ab 2, on all cores and on one.
# Against stock rpict: run side by side when rpict and oconv are on PATH, else stock's recorded
# figures (tests/data/reference/cornell/README.md: 42-51 s at -ab 1, 255 s at -ab 2, one core of
# this machine kind; its pictures are in that folder). Error: the render reduced to 128x128 by
# 4x4 block averaging against cornell_128_ab1_converged.hdr (stock, -aa 0 -ad 4096), as the
# reference README compares (means, clamped rRMS of 4x4 block means), plus the rRMS over the
# lamp-free blocks (bench/ambient_error.cpp says why), and against stock's own 512 picture.
# Usage: bench/ambient.sh [build/bin]
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
lib="$bin/../rtrace_core/librtrace_core.a"
[ -f "$lib" ] || { echo "ambient.sh: no $lib (build the rtrace_core target)" >&2; exit 1; }
g++ -O2 -std=c++17 -I"$src" "$src/bench/ambient_error.cpp" "$lib" -lpthread -o "$tmp/ambient_error"
cd "$src/tests/data/reference/cornell"
cores=$(nproc)
conv=cornell_128_ab1_converged.hdr
echo "Cornell box 512x512 -ps 1, rpict defaults ($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg))"

# run NAME CMD...: times a command; prints "wall cpu peak_MB" into $tmp/NAME.t
run() {
	local name=$1
	shift
	/usr/bin/time -f "%e %U %S %M" -o "$tmp/$name.t" "$@" > "$tmp/$name.hdr" 2> "$tmp/$name.err"
	awk '{printf "%.2f %.2f %.1f\n", $1, $2 + $3, $4 / 1024}' "$tmp/$name.t" > "$tmp/$name.s"
}

stock_live=0
if command -v rpict > /dev/null && command -v oconv > /dev/null; then
	stock_live=1
	oconv -f cornell.rad > "$tmp/cornell.oct" 2> /dev/null
fi
for ab in 1 2; do
	echo
	echo "-ab $ab"
	if [ $stock_live = 1 ]; then
		run stock$ab rpict -vf cornell.vf -x 512 -y 512 -ps 1 -ab $ab "$tmp/cornell.oct"
		read -r sw sc sm < "$tmp/stock$ab.s"
		stockpic="$tmp/stock$ab.hdr"
		printf '  stock rpict (this run)  %7.2f s wall %7.2f s cpu %6.1f MB peak\n' "$sw" "$sc" "$sm"
	else
		[ $ab = 1 ] && sw=46.5 || sw=255
		stockpic=cornell_512_ab${ab}_ps1.hdr
		printf '  stock rpict (recorded)  %7.2f s wall (one core; %s)\n' "$sw" "$([ $ab = 1 ] && echo "42-51 s" || echo "255 s")"
	fi
	for n in $cores 1; do
		run q$ab-$n "$bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 -ab $ab -w- -t 10000 -n $n cornell.rad
		read -r w c m < "$tmp/q$ab-$n.s"
		recs=$(sed -n 's/.*ambient: \([0-9]*\) records.*/\1/p' "$tmp/q$ab-$n.err")
		rays=$(sed -n 's/.* \([0-9]*\) ambient rays.*/\1/p' "$tmp/q$ab-$n.err")
		mb=$(sed -n 's/.* \([0-9.]*\) MB of.*/\1/p' "$tmp/q$ab-$n.err")
		printf '  qsrpict -n %-2d           %7.2f s wall %7.2f s cpu %6.1f MB peak   %.3f of stock   %s records (%s MB), %s ambient rays\n' \
			"$n" "$w" "$c" "$m" "$(echo "$w $sw" | awk '{print $1 / $2}')" "$recs" "$mb" "$rays"
	done
	echo "  error against $conv (reduced 4x4; mean, clamped rRMS4, lamp-free rRMS4):"
	echo "    stock:   $("$tmp/ambient_error" $conv "$stockpic")"
	echo "    qsrpict: $("$tmp/ambient_error" $conv "$tmp/q$ab-$cores.hdr")"
	echo "  qsrpict -n $cores against stock's 512x512 picture: $("$bin/pcompare" "$stockpic" "$tmp/q$ab-$cores.hdr" | tail -2 | tr '\n' ' ')"
done
echo
echo "Cache bound: at most 1048576 records (112 MB) and 524288 blocks of 8 octree nodes (96 MB) per"
echo "process; past them values are computed and used but not kept. Below it, a record is made only"
echo "where no record of its level reaches, so their number is bounded by the surface area that rays"
echo "reach over (aa x cube/-ar)^2, per level."
