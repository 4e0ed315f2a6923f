#!/bin/bash
# snapshot_instanced.sh: snapshot draws many placements of one file by instanced draws, with no
# limit on what they place: mesh.rad's two cabs (tests/data/octrees) placed after a block of
# 17576 more copies behind the camera, 4.2 million placed triangles in all (copying each
# placement's surfaces stopped at 4 million and left the cabs in view out). Its -ab 0 preview
# against qsrpict's picture: nothing left out, mean within 2%, clamped rRMS of 4x4 means within
# 0.12 (as snapshot_instances.sh), and the -t report counts every placement.
set -u
BIN=${QSR_BIN:?}; DATA=${QSR_DATA:?}
[ -x "$BIN/snapshot" ] || { echo "snapshot_instanced: snapshot not built (QSR_SNAPSHOT=OFF)"; exit 0; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$DATA"/octrees/cab.rtm "$DATA"/octrees/mesh.vf "$tmp"/ && cd "$tmp" || exit 1
# mesh.rad's records up to its cabs, the block (26^3 cabs 3 units apart, behind the view point
# and away from the lamp's light on the floor), then the two cabs the view sees.
sed -n '/^cab_paint mesh cab_a/q;p' "$DATA"/octrees/mesh.rad > many.rad
awk 'BEGIN {
	for (i = 0; i < 26; ++i) for (j = 0; j < 26; ++j) for (k = 0; k < 26; ++k)
		printf "cab_paint mesh far%d_%d_%d\n9 cab.rtm -t -11.1 -4.9 -14.875 -t %d %d %d\n0\n0\n\n",
			i, j, k, -40 + 3 * i, -100 + 3 * j, 3 * k
}' >> many.rad
sed -n '/^cab_paint mesh cab_a/,$p' "$DATA"/octrees/mesh.rad >> many.rad
fail=0
opts="-vf mesh.vf -x 96 -y 96"
"$BIN/qsrpict" $opts -ps 1 -pj 0 -ab 0 -w- many.rad > q.hdr || { echo "FAIL: qsrpict"; exit 1; }
"$BIN/snapshot" $opts -t 1 -o s.hdr many.rad 2> s.err || { echo "FAIL: snapshot: $(cat s.err)"; exit 1; }
if grep -q "not drawn" s.err; then echo "FAIL: $(grep "not drawn" s.err)"; fail=1; fi
if grep -q "17578 placements of 1 files, 4218720 triangles drawn instanced" s.err; then
	echo "ok   $(grep placements s.err)"
else
	echo "FAIL: the report does not count 17578 placements of 240 triangles: $(cat s.err)"; fail=1
fi
if out=$("$BIN/pcompare" -m 0.02 -c 0.12 q.hdr s.hdr); then
	echo "ok   many.rad: $(echo "$out" | tail -2 | tr '\n' ' ')"
else
	echo "FAIL many.rad: $(echo "$out" | tr '\n' ' ')"; fail=1
fi
exit $fail
