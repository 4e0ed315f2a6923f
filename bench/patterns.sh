#!/bin/bash
# patterns.sh: what patterns cost (issue 14's figure): the 512x512 Cornell box at -ab 0 -ps 1 with
# every material under an fnoise3 brightfunc and a texfunc (normal perturbation), against the same
# scene without them; goal at most 1.5x. User CPU seconds, best of 3 runs each, on one thread
# (the machine may be shared: user CPU is steadier than wall time there, but still moves with
# the load). With valgrind installed, also the instructions each render executes (callgrind),
# which do not move with the load: the figure to compare changes by.
#   bench/patterns.sh [build/bin [stock/bin]]   stock/bin: a Radiance build's rpict, run the same
#   way (RAYPATH=.:../shared/radiance-lib) for its own ratio.
#   QSR_BENCH_SIZE=256 for a quicker run.
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
stock=${2:-}
[ -z "$stock" ] || stock=$(cd "$stock" && pwd)
size=${QSR_BENCH_SIZE:-512}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ref="$here/tests/data/reference/cornell"
cp "$ref/cornell.rad" "$ref/cornell.vf" "$tmp"
cd "$tmp"
{
	printf 'void brightfunc noise\n2 .8+.2*fnoise3(Px/40,Py/40,Pz/40) .\n0\n0\n'
	printf 'noise texfunc bumps\n4 .05*noise3x(Px/20,Py/20,Pz/20) .05*noise3y(Px/20,Py/20,Pz/20)\n'
	printf '\t.05*noise3z(Px/20,Py/20,Pz/20) .\n0\n0\n'
	sed 's/^void \(plastic\|light\) /bumps \1 /' cornell.rad
} > patterned.rad
grep -c '^bumps ' patterned.rad > /dev/null || { echo "patterns.sh: no material patterned" >&2; exit 1; }
args=(-vf cornell.vf -x "$size" -y "$size" -ps 1 -ab 0)
pre=() # what runs the renderer: nothing, or callgrind
qsr() { "${pre[@]}" "$bin/qsrpict" "${args[@]}" -w- -n 1 "$1"; }
rad() { RAYPATH=".:$here/../shared/radiance-lib" "${pre[@]}" "$stock/rpict" "${args[@]}" -w "${1%.rad}.oct"; }
cpu() { # tool scene -> best user CPU seconds of 3
	local best=999 u TIMEFORMAT=%U
	for i in 1 2 3; do
		u=$( { time "$1" "$2" > out.hdr 2> /dev/null; } 2>&1 | tail -1)
		if awk -v a="$u" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$u; fi
	done
	echo "$best"
}
instr() { # tool scene -> instructions executed (callgrind)
	pre=(valgrind --tool=callgrind --callgrind-out-file=cg.out --log-file=cg.log)
	"$1" "$2" > out.hdr
	pre=()
	sed -n 's/.*Collected : \([0-9]*\).*/\1/p' cg.log
}
ratio() { echo "$1 $2" | awk '{printf "%.2f", $1/$2}'; }
report() { # name tool
	local plain pat
	plain=$(cpu "$2" cornell.rad)
	pat=$(cpu "$2" patterned.rad)
	printf '%s, user CPU (best of 3)\n' "$1"
	printf '  without patterns                   %8.2f s\n' "$plain"
	printf '  fnoise3 brightfunc + texfunc       %8.2f s   %sx (goal <= 1.5)\n' "$pat" "$(ratio "$pat" "$plain")"
	if command -v valgrind > /dev/null; then
		plain=$(instr "$2" cornell.rad)
		pat=$(instr "$2" patterned.rad)
		printf '%s, instructions (callgrind)\n' "$1"
		printf '  without patterns                   %8.1f M\n' "$(echo "$plain" | awk '{print $1/1e6}')"
		printf '  fnoise3 brightfunc + texfunc       %8.1f M   %sx\n' "$(echo "$pat" | awk '{print $1/1e6}')" "$(ratio "$pat" "$plain")"
	fi
}
if [ -n "$stock" ]; then # stock renders octrees
	for f in cornell patterned; do
		RAYPATH=".:$here/../shared/radiance-lib" "$stock/oconv" "$f.rad" > "$f.oct" 2> /dev/null
	done
fi
printf 'Cornell %dx%d -ab 0 -ps 1, one thread\n' "$size" "$size"
report "qsrpict" qsr
[ -z "$stock" ] || report "stock rpict" rad
