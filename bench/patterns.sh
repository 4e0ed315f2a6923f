#!/bin/bash
# patterns.sh: what patterns cost (issue 14's figure): the 512x512 Cornell box at -ab 0 -ps 1 with
# every material under an fnoise3 brightfunc and a texfunc (normal perturbation), against the same
# scene without them; goal at most 1.5x. User CPU seconds, best of 3 runs each, on one thread
# (the machine may be shared: user CPU is steadier than wall time there).
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ref="$(dirname "$0")/../tests/data/reference/cornell"
cp "$ref/cornell.rad" "$ref/cornell.vf" "$tmp"
cd "$tmp"
{
	printf 'void brightfunc noise\n2 .8+.2*fnoise3(Px/40,Py/40,Pz/40) .\n0\n0\n'
	printf 'noise texfunc bumps\n4 .05*noise3x(Px/20,Py/20,Pz/20) .05*noise3y(Px/20,Py/20,Pz/20)\n'
	printf '\t.05*noise3z(Px/20,Py/20,Pz/20) .\n0\n0\n'
	sed 's/^void \(plastic\|light\) /bumps \1 /' cornell.rad
} > patterned.rad
grep -c '^bumps ' patterned.rad > /dev/null || { echo "patterns.sh: no material patterned" >&2; exit 1; }
run() { # scene -> best user CPU seconds
	local best=999
	for i in 1 2 3; do
		local u; u=$( { /usr/bin/time -f "%U" "$bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 -ab 0 -w- -n 1 "$1" > "${1%.rad}.hdr"; } 2>&1 | tail -1)
		if awk -v a="$u" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$u; fi
	done
	echo "$best"
}
plain=$(run cornell.rad)
pat=$(run patterned.rad)
printf 'Cornell 512x512 -ab 0 -ps 1, one thread, user CPU (best of 3)\n'
printf '  without patterns                   %6.2f s\n' "$plain"
printf '  fnoise3 brightfunc + texfunc       %6.2f s   %.2fx (goal <= 1.5)\n' "$pat" "$(echo "$pat $plain" | awk '{print $1/$2}')"
