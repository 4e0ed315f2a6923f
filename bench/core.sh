#!/bin/bash
# core.sh: the core's speed figures from one run (README.md, "Speed"): the 512x512 Cornell box at -ab 0 -ps 1,
# on one thread and on all cores, against stock rpict's 0.67 s (one core, this machine kind;
# tests/data/reference/cornell/README.md). Best of 3 runs each; wall and CPU seconds.
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
cd "$(dirname "$0")/../tests/data/reference/cornell"
stock=0.67
cores=$(nproc)
run() { # threads -> "wall cpu"
	local best=999 cpu=0
	for i in 1 2 3; do
		local t; t=$( { /usr/bin/time -f "%e %U %S" "$bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 -ab 0 -w- -n "$1" cornell.rad > /tmp/qsr_bench_core.hdr; } 2>&1 | tail -1)
		local w; w=$(echo "$t" | awk '{print $1}')
		if awk -v a="$w" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$w; cpu=$(echo "$t" | awk '{print $2+$3}'); fi
	done
	echo "$best $cpu"
}
read w1 c1 <<< "$(run 1)"
read wn cn <<< "$(run "$cores")"
rays=$("$bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 -ab 0 -w- -t 100 cornell.rad 2>&1 >/dev/null | grep -o "[0-9]* rays" | head -1)
printf 'Cornell 512x512 -ab 0 -ps 1 (%s)\n' "$rays"
printf '  stock rpict, 1 core          %6.2f s\n' $stock
printf '  qsrpict -n 1                 %6.2f s wall  %6.2f s cpu   %.2fx of stock\n' "$w1" "$c1" "$(echo "$w1 $stock" | awk '{print $1/$2}')"
printf '  qsrpict -n %-2d                %6.2f s wall  %6.2f s cpu   %.2fx of stock (goal <= 0.5)\n' "$cores" "$wn" "$cn" "$(echo "$wn $stock" | awk '{print $1/$2}')"
"$bin/pcompare" -m 0.02 cornell_512_ab0_ps1.hdr /tmp/qsr_bench_core.hdr | sed 's/^/  vs stock: /'
