#!/bin/bash
# farm.sh: the figures of docs/farm.md, measured in one run. (1) The overhead of tiling on one
# machine: the Cornell box in 16 tiles through qsrfarm (GNU parallel, this host only) against one
# qsrpict process on the same cores, in CPU seconds (user + system: this machine is shared by
# other sessions, so wall times mean little), for the tiles' processes alone and for everything
# qsrfarm ran, with how close the tiled picture is to the one-process one. (2) The per-tile costs
# at -ab 2 (8x8 tiles at 256x256 and 512x512, so that what grows with the pixels can be told from
# what does not), and from them the paper estimate of a 4096x4096 -ab 2 picture on 1, 8 and 64
# nodes of NODE_CORES cores.
#   bench/farm.sh [bin]      NODE_CORES=32 by default; PAPER_SCENE=room measures the per-tile costs
#                            on scenes/room instead of the Cornell box; OVERHEAD_SCENE=room the
#                            overhead; OVERHEAD_SETTINGS replaces its list of settings (one a line,
#                            "RES qsrpict-options[:first-pass divisor]"); PARTS="overhead paper" by default
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
node_cores=${NODE_CORES:-32}
cores=$(nproc)
command -v parallel >/dev/null || { echo "farm.sh: GNU parallel is not installed (Debian: parallel)"; exit 1; }
src=$(cd "$(dirname "$0")/../tests/data/reference/cornell" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src/cornell.rad" "$src/cornell.vf" "$work"
paper_scene=${PAPER_SCENE:-cornell}
overhead_scene=${OVERHEAD_SCENE:-cornell}
parts=${PARTS:-overhead paper}
for sc in "$paper_scene" "$overhead_scene"; do
	[ "$sc" = cornell ] || cp "$(dirname "$0")/../scenes/$sc"/* "$work"
done
cd "$work"

# qsrpict and qsrmerge through wrappers that log each process's CPU seconds: "cpu TAG user sys",
# TAG the tile (-pT_C_R_i) or the tool's name (the one process, the first pass, the merge).
for t in qsrpict qsrmerge; do
	cat >"wrap_$t" <<-WRAP
		#!/bin/bash
		what=\$(echo "\$*" | grep -o -- '-pT [0-9]* [0-9]* [0-9]*' || true)
		[ -n "\$what" ] || what=$t
		exec /usr/bin/time -a -o $work/cpu.log -f "cpu \${what// /_} %U %S" $bin/$t "\$@"
	WRAP
	chmod +x "wrap_$t"
done
cpu_of() { # tag pattern -> the summed user + system seconds of the logged processes
	awk -v p="$1" '$1 == "cpu" && $2 ~ p { s += $3 + $4 } END { printf "%.2f", s }' cpu.log
}
one_cpu() { # qsrpict options -> CPU seconds of one process (one.hdr)
	: >cpu.log
	./wrap_qsrpict "$@" "${scene:-cornell}.rad" >one.hdr
	cpu_of '^qsrpict$'
}
farm_cpu() { # grid, first-pass divisor, qsrpict options -> "tiles first-pass all" CPU seconds (farm.hdr)
	local grid=$1 first=$2
	shift 2
	: >cpu.log
	rm -f farm.hdr
	env QSRPICT="$work/wrap_qsrpict" QSRMERGE="$work/wrap_qsrmerge" /usr/bin/time -o all.time -f "%U %S" \
		"$bin/qsrfarm" -engine parallel -jobs "$cores" -tiles "$grid" -ambient "$first" ${farm_extra:-} -o farm.hdr -- "$@" "${scene:-cornell}.rad" 2>farm.err ||
		{ echo "farm.sh: qsrfarm failed: $(tail -n 2 farm.err)" >&2; exit 1; }
	echo "$(cpu_of '^-pT') $(cpu_of '^qsrpict$') $(awk '{ printf "%.2f", $1 + $2 }' all.time)"
}
pct() { echo "$1 $2" | awk '{ printf "%+.1f%%", 100 * ($1 / $2 - 1) }'; }

if [[ $parts == *overhead* ]]; then
echo "== Tiling overhead on one machine ($cores cores): $overhead_scene in 16 tiles (4x4) on GNU parallel -jobs $cores,"
echo "   each tile -n 1, against one qsrpict -n $cores. CPU seconds (user + system), one run each, on a machine shared"
echo "   with other sessions (so no wall times). tiles: the tiles' qsrpict processes; first: the ambient first pass;"
echo "   all: everything qsrfarm ran (tiles, first pass, parallel, shells, merge). The one process writes the same -af."
printf '   %-36s %6s %6s %7s %6s %6s %7s   %s\n' setting one tiles "" first all "" "tiled vs one: mean diff R G B, rrms"
declare -A one_of
settings=("1024 -ab 0 -ps 1" "1024 -ab 0" "512 -ab 1" "512 -ab 1 -af a.amb:0" "512 -ab 1 -af a.amb:8"
	"512 -ab 1 -af a.amb -exact:8" "512 -ab 2" "512 -ab 2 -af a.amb:0" "512 -ab 2 -af a.amb:4" "512 -ab 2 -af a.amb:8"
	"512 -ab 2 -af a.amb -exact:8" "1536 -ab 1 -af a.amb:8" "1536 -ab 1 -af a.amb -exact:8")
# (-exact in a setting goes to qsrfarm: its rounds are counted in "tiles" and "all", and the
# picture is compared with one process reading a copy of the farm's final ambient file.)
# OVERHEAD_SETTINGS (one setting per line) replaces the list, e.g. a picture of a minute's CPU.
[ -z "${OVERHEAD_SETTINGS:-}" ] || mapfile -t settings <<<"$OVERHEAD_SETTINGS"
for setting in "${settings[@]}"; do
	first=0
	if [[ $setting == *:* ]]; then first=${setting##*:} setting=${setting%:*}; fi
	# shellcheck disable=SC2206
	s=($setting)
	res=${s[0]}
	opts=("${s[@]:1}")
	farm_extra=
	if [[ " ${opts[*]} " == *" -exact "* ]]; then
		farm_extra=-exact
		for k in "${!opts[@]}"; do [ "${opts[k]}" = -exact ] && unset 'opts[k]'; done
		opts=("${opts[@]}")
	fi
	key="$res${opts[*]// /}"
	if [ -z "${one_of[$key]:-}" ]; then
		rm -f a.amb
		one_of[$key]=$(scene=$overhead_scene one_cpu -vf $overhead_scene.vf -x "$res" -y "$res" -w- -n "$cores" "${opts[@]}")
		cp one.hdr "one_$key.hdr"
	fi
	rm -f a.amb
	read -r ct cf ca <<<"$(scene=$overhead_scene farm_cpu 4x4 "$first" -vf $overhead_scene.vf -x "$res" -y "$res" -w- -n 1 "${opts[@]}")"
	close=$("$bin/pcompare" "one_$key.hdr" farm.hdr | awk '/^mean diff/ { m = $3 " " $4 " " $5 } /^rrms / { r = $2 } END { print m ", " r }')
	label="$res ${opts[*]}"
	if [ -n "$farm_extra" ]; then # the claim of -exact: one process with the farm's file, same bytes
		cp a.amb b.amb
		"$bin/qsrpict" -vf $overhead_scene.vf -x "$res" -y "$res" -w- -n "$cores" "${opts[@]//a.amb/b.amb}" "$overhead_scene.rad" >exact.hdr
		body() { sed '1,/^$/d' "$1" | tail -n +2; }
		if cmp -s <(body exact.hdr) <(body farm.hdr); then same=yes; else same=NO; fi
		close="$close; one process with the farm's file: same bytes $same ($(grep -c 'every tile again' farm.err) more rounds)"
		label="$label -exact"
	fi
	if [[ $setting == *-af* ]]; then
		if [ "$first" = 0 ]; then label="$label, no first pass"; else label="$label, first 1/$first"; fi
	fi
	printf '   %-36s %6.2f %6.2f %7s %6.2f %6.2f %7s   %s\n' "$label" "${one_of[$key]}" "$ct" "$(pct "$ct" "${one_of[$key]}")" \
		"$cf" "$ca" "$(pct "$ca" "${one_of[$key]}")" "$close"
done

echo
# The machinery of tiling alone, in instructions (callgrind; deterministic, unlike CPU seconds):
# 16 tiles against one process at -ab 0, each on one thread.
if [ "${CALLGRIND:-1}" != 0 ] && command -v valgrind >/dev/null; then # CALLGRIND=0 skips it
	ir() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | awk '/Collected :/ { print $4 }'; }
	echo
	echo "== Instructions (callgrind), 256x256 -ab 0 on one thread: 16 tiles (-pT 4 4 i) against one process"
	for ps in 1 4; do
		o=(-vf cornell.vf -x 256 -y 256 -ps $ps -w- -n 1)
		i1=$(ir "$bin/qsrpict" "${o[@]}" cornell.rad)
		it=0
		for i in $(seq 0 15); do it=$((it + $(ir "$bin/qsrpict" "${o[@]}" -pT 4 4 "$i" cornell.rad))); done
		i0=$(ir "$bin/qsrpict" -vf cornell.vf -x 1 -y 1 -w- -n 1 cornell.rad)
		echo "   -ps $ps: one $i1, tiles $it ($(pct "$it" "$i1")); of which 16 process starts (scene read) $((16 * i0))"
	done
fi

fi # overhead

[[ $parts == *paper* ]] || exit 0
echo
echo "== Per-tile costs ($paper_scene), -ab 2, 8x8 tiles each -n 1, with a shared ambient file filled by a first pass at 1/8"
declare -A tiles first merge one
for res in 256 512; do
	rm -f a.amb
	one[$res]=$(scene=$paper_scene one_cpu -vf $paper_scene.vf -x $res -y $res -w- -n "$cores" -ab 2)
	rm -f a.amb
	read -r t f _ <<<"$(scene=$paper_scene farm_cpu 8x8 8 -vf $paper_scene.vf -x $res -y $res -w- -n 1 -ab 2 -af a.amb)"
	tiles[$res]=$t first[$res]=$f merge[$res]=$(cpu_of '^qsrmerge$')
	awk '$1 == "cpu" && $2 ~ /^-pT/ { print $3 + $4 }' cpu.log >"tiles_$res.txt"
	sort -n "tiles_$res.txt" | awk -v r=$res '{ v[NR] = $1; s += $1 } END {
		printf "   %dx%d: 64 tiles, %.2f s CPU; per tile min %.3f median %.3f max %.3f s (max/mean %.2f)\n",
			r, r, s, v[1], v[int((NR + 1) / 2)], v[NR], v[NR] / (s / NR) }'
	echo "     one process ${one[$res]} s CPU; first pass ($((res / 8))x$((res / 8))) ${first[$res]} s; merge ${merge[$res]} s;" \
		"$(($(stat -c %s a.amb) / 69)) records in the ambient file"
done

# The merge's cost per pixel, from a picture large enough to time: 2048x2048 in 16 cheap tiles.
for i in $(seq 0 15); do "$bin/qsrpict" -vf $paper_scene.vf -x 2048 -y 2048 -ps 16 -w- -pT 4 4 "$i" -o "m$i.hdr" $paper_scene.rad; done
: >cpu.log
./wrap_qsrmerge -o m.hdr $(printf 'm%d.hdr ' $(seq 0 15))
merge2k=$(cpu_of '^qsrmerge$')
echo "   merge of 2048x2048 in 16 tiles: $merge2k s CPU ($(($(stat -c %s m.hdr) / 1024)) KB)"

echo
echo "== On paper ($paper_scene): 4096x4096 -ab 2 in 256 tiles (16x16) on nodes of $node_cores cores, one tile at a time per node on all"
echo "   its cores (qsrpict -n $node_cores, assumed to scale with the cores); each cost fitted as a x pixels + b"
echo "   through the two sizes above (b: what does not grow with the pixels, the ambient records over the surfaces);"
echo "   the first pass at 1/8 is a 512x512 render: the one process measured above. One process at 4096x4096"
echo "   is taken as the first pass's records and the tiles' pixels: at that size its pixels find records as"
echo "   the tiles' do (its own fit through 256 and 512, where the records are much of the cost, is printed too)"
python3 - "${one[256]}" "${one[512]}" "${first[256]}" "${first[512]}" "${tiles[256]}" "${tiles[512]}" "$merge2k" \
	"$node_cores" tiles_512.txt <<'PY'
import sys
one256, one512, f256, f512, t256, t512, merge2k, cores = map(float, sys.argv[1:9])
shares = [float(l) for l in open(sys.argv[9]) if l.strip()]


def fit(c1, p1, c2, p2, p):
    a = max(0.0, (c2 - c1) / (p2 - p1))
    b = max(0.0, c2 - a * p2)
    return a * p + b, a, b


P = lambda r: float(r) ** 2
naive, a1, b1 = fit(one256, P(256), one512, P(512), P(4096))
firstc = one512  # the first pass at 1/8 of 4096: a 512x512 render
tilesc, at, bt = fit(t256, P(256), t512, P(512), P(4096))
one = firstc + tilesc
merge = merge2k * P(4096) / P(2048)
total = sum(shares)
# Each 8x8 tile's measured share of the CPU, split in four for the 16x16 grid.
tiles = sorted([x / total * tilesc / 4 for x in shares for _ in range(4)], reverse=True)


def makespan(nodes):
    load = [0.0] * nodes
    for t in tiles:  # the longest first onto the least loaded node (a queue of tasks, near enough)
        i = load.index(min(load))
        load[i] += t / cores
    return max(load)


print(f"   first pass at 512x512: {firstc:.1f} s CPU; tiles: {at * 1e6:.2f} us/pixel + {bt:.1f} s -> {tilesc:.0f} s; "
      f"one process {one:.0f} s (its own fit: {a1 * 1e6:.2f} us/pixel + {b1:.1f} s -> {naive:.0f} s); merge (one core) {merge:.1f} s")
print(f"   {'nodes':>5} {'first pass':>10} {'tiles':>8} {'merge':>7} {'wall':>8} {'speed-up':>9}")
print(f"   {1:>5} {'-':>10} {one / cores:>7.1f}s {'-':>7} {one / cores:>7.1f}s {1.0:>8.1f}x   one process, no tiles")
for n in (1, 8, 64):
    fp = firstc / cores  # one process on one node before any tile: the serial part
    ms = makespan(n)
    wall = fp + ms + merge
    print(f"   {n:>5} {fp:>9.1f}s {ms:>7.1f}s {merge:>6.1f}s {wall:>7.1f}s {one / cores / wall:>8.2f}x   256 tiles")
PY
