#!/bin/bash
# octree.sh: memory and speed of octree input, instances and meshes, measured in one run.
#
#   [STOCK_RADIANCE=/path/to/radiance/bin] bash bench/octree.sh [qsr-bin]
#
# (a) a 1M-triangle mesh (a 708 x 708 grid with normals and (u,v) from gen_mesh.py, compiled by
#     stock obj2mesh): qsrpict reading it and building its hierarchy, rendering 4x4 pixels; goal
#     2 s wall. (b) 1000 instances of a frozen octree of 100k triangles (gen_mesh.py rad, stock
#     oconv -f) at 512x512 -ab 0; goal: peak memory within 2 GB. (c) octrees give the same
#     pixels as their scene files: the reference octrees in SHARED/reference/octrees, and with
#     stock the octrees made here.
# Each row gives wall, user+system CPU seconds and peak memory (/usr/bin/time), for qsrpict (and
# in (b) snapshot's preview of the same view) and, with STOCK_RADIANCE, stock rpict on stock's
# octree. The machine may be shared: wall times then
# mean little; INSTR=1 adds qsrpict's instruction count on one thread (valgrind callgrind), which
# does not depend on load. Without STOCK_RADIANCE the parts that need stock's obj2mesh and oconv
# to make their input are skipped (or give MESH=file.rtm for (a)); (b) then names its triangles
# with an unfrozen octree written by gen_mesh.py.
# Environment: QSR_THREADS (default: all cores), SHARED (default: ../shared beside the
# repository), KEEP (a folder to keep the inputs in between runs; they take about 200 MB).
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$top/build/bin}" && pwd)
shared=${SHARED:-$top/../shared}
threads=${QSR_THREADS:-$(nproc)}
stock=${STOCK_RADIANCE:+$(cd "$STOCK_RADIANCE" && pwd)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
work=$tmp/work
[ -n "${KEEP:-}" ] && work=$KEEP
mkdir -p "$work" && work=$(cd "$work" && pwd)
export RAYPATH=.:${STOCK_RAYPATH:-$shared/radiance-lib}

measure() { # label command... (stdout to $tmp/out.hdr) -> a row "label wall cpu MB"
	local label=$1; shift
	/usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$@" > "$tmp/out.hdr" 2> "$tmp/err" || {
		echo "octree.sh: fatal - $label failed: $(tail -1 "$tmp/err")" >&2; exit 1; }
	awk -v l="$label" '{printf "  %-34s wall %7.2f s  cpu %7.2f s  peak %7.1f MB\n", l, $1, $2 + $3, $4 / 1024}' "$tmp/time"
}
instr() { # label command... -> instruction count on one thread
	[ "${INSTR:-0}" = 1 ] || return 0
	local label=$1; shift
	valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$@" > /dev/null 2> "$tmp/cgerr" || return 0
	awk -v l="$label" '/Collected/ {printf "  %-34s %.3g instructions (callgrind, -n 1)\n", l, $4}' "$tmp/cgerr"
}
peak_mb() { awk '{print $4 / 1024}' "$tmp/time"; }
wall_s() { awk '{print $1}' "$tmp/time"; }

echo "octree.sh: qsrpict -n $threads${stock:+, stock rpict from $stock}; $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"

# --- (a) reading a 1M-triangle mesh and building its hierarchy
echo "(a) a 1M-triangle mesh: read, hierarchy built, 4x4 pixels rendered (goal: 2 s wall)"
mesh=${MESH:-}
if [ -z "$mesh" ] && [ -n "$stock" ]; then
	mesh=$work/grid.rtm
	if [ ! -s "$mesh" ]; then
		python3 "$top/bench/gen_mesh.py" obj 708 "$work/grid.obj"
		"$stock/obj2mesh" "$work/grid.obj" "$mesh" 2> /dev/null
		rm -f "$work/grid.obj"
	fi
fi
if [ -z "$mesh" ]; then
	echo "  skipped: set STOCK_RADIANCE (its obj2mesh compiles the mesh) or MESH=file.rtm"
else
	printf 'void light bright\n0\n0\n3 1000 1000 1000\nbright source sun\n0\n0\n4 .3 .4 1 2\n' > "$work/grid.rad"
	printf 'void plastic grid\n0\n0\n5 .6 .6 .6 0 0\ngrid mesh big\n1 %s\n0\n0\n' "$mesh" >> "$work/grid.rad"
	view="-vp 0.5 0.5 3 -vd 0 0 -1 -vu 0 1 0 -vh 30 -vv 30 -x 4 -y 4 -ps 1 -pj 0 -ab 0"
	cd "$work"
	measure "qsrpict" "$bin/qsrpict" $view -n "$threads" grid.rad
	qw=$(wall_s)
	instr "qsrpict" "$bin/qsrpict" $view -n 1 grid.rad
	if [ -n "$stock" ]; then
		"$stock/oconv" grid.rad > grid.oct
		measure "stock rpict (octree made beforehand)" "$stock/rpict" $view grid.oct
	fi
	awk -v w="$qw" 'BEGIN {printf "  goal %s (wall %.2f s <= 2 s)\n", w <= 2 ? "met" : "not met", w}'
fi

# --- (b) 1000 instances of an octree of 100k triangles
echo "(b) 1000 instances of a 100k-triangle octree, 512x512 -ab 0 (goal: peak memory <= 2 GB)"
cd "$work"
if [ -n "$stock" ]; then
	[ -s tri.oct ] || { python3 "$top/bench/gen_mesh.py" rad 100000 tri.rad && "$stock/oconv" -f tri.rad > tri.oct; }
else
	# Without stock oconv: the same triangles in tri.rad, named by an unfrozen octree of our own.
	[ -s tri.oct ] || python3 "$top/bench/gen_mesh.py" oct 100000 tri.oct
fi
{
	printf 'void light bright\n0\n0\n3 1000 1000 1000\nbright source sun\n0\n0\n4 .3 .4 1 2\n'
	printf 'void plastic floor\n0\n0\n5 .4 .4 .4 0 0\nfloor polygon ground\n0\n0\n12 -1 -1 -0.5 31 -1 -0.5 31 31 -0.5 -1 31 -0.5\n'
	for i in $(seq 0 999); do
		printf 'void instance c%d\n7 tri.oct -rz %d -t %d %d %d\n0\n0\n' $i $((i * 37 % 360)) \
			$((i % 10 * 3)) $((i / 10 % 10 * 3)) $((i / 100 * 3))
	done
} > many.rad
view="-vp -12 -12 40 -vd 1 1 -1.1 -vu 0 0 1 -vh 50 -vv 50 -x 512 -y 512 -ps 1 -pj 0 -ab 0"
measure "qsrpict" "$bin/qsrpict" $view -n "$threads" many.rad
qm=$(peak_mb)
cp "$tmp/out.hdr" many_rad.hdr
# snapshot's preview of the same view: one upload per file, one instanced draw per placement run.
if [ -x "$bin/snapshot" ]; then
	measure "snapshot (preview)" "$bin/snapshot" $view many.rad
	"$bin/pcompare" many_rad.hdr "$tmp/out.hdr" 2> /dev/null | awk '/mean diff/ {printf "  snapshot against qsrpict: mean diff %s %s %s\n", $3, $4, $5}' || true
fi
if [ -n "$stock" ]; then
	"$stock/oconv" many.rad > many.oct
	measure "stock rpict" "$stock/rpict" $view many.oct
fi
awk -v m="$qm" 'BEGIN {printf "  goal %s (qsrpict peak %.0f MB <= 2048 MB)\n", m <= 2048 ? "met" : "not met", m}'

# --- (c) octree input gives the pixels of its scene files
echo "(c) rendering an octree gives the same pixels as rendering its scene files"
body() { sed '1,/^$/d' "$1"; }
same() { # label dir octree scene view-options
	local label=$1 dir=$2 oct=$3 rad=$4; shift 4
	(cd "$dir" && "$bin/qsrpict" "$@" -n "$threads" "$rad" > "$tmp/a.hdr" 2> /dev/null &&
		"$bin/qsrpict" "$@" -n "$threads" "$oct" > "$tmp/b.hdr" 2> /dev/null) || {
		printf '  %-34s failed to render\n' "$label"; return; }
	if cmp -s <(body "$tmp/a.hdr") <(body "$tmp/b.hdr"); then r="same bytes"; else r="DIFFERENT"; fi
	printf '  %-34s %s\n' "$label" "$r"
}
ref=$shared/reference
if [ -d "$ref/octrees" ]; then
	for s in box_plastic curved xform_alias; do
		same "$s (frozen)" "$ref" "octrees/${s}_frozen.oct" $s.rad -vf $s.vf -x 128 -y 128 -ab 0
	done
	same "cornell (unfrozen)" "$ref/cornell" ../octrees/cornell.oct cornell.rad -vf cornell.vf -x 128 -y 128 -ab 1
	same "cornell (frozen)" "$ref/cornell" ../octrees/cornell_frozen.oct cornell.rad -vf cornell.vf -x 128 -y 128 -ab 1
	same "mesh (unfrozen)" "$ref/octrees" mesh.oct mesh.rad -vf mesh.vf -x 128 -y 128 -ab 0
	same "mesh (frozen)" "$ref/octrees" mesh_frozen.oct mesh.rad -vf mesh.vf -x 128 -y 128 -ab 0
else
	echo "  skipped the reference octrees: $ref/octrees not found"
fi
if [ -n "$stock" ] && [ -s "$work/many.oct" ]; then
	same "1000 instances (unfrozen)" "$work" many.oct many.rad -vp -12 -12 40 -vd 1 1 -1.1 -vu 0 0 1 -x 128 -y 128 -ab 0
	(cd "$work" && "$stock/oconv" -f tri.rad > tri_frozen.oct)
	same "100k triangles (frozen)" "$work" tri_frozen.oct tri.rad -vp 0.5 -2 0.5 -vd 0 1 0 -x 128 -y 128 -ab 0
fi
