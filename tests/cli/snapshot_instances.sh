#!/bin/bash
# snapshot_instances.sh: snapshot draws instances and meshes (instanced draws of each file by
# the placements' transforms, a replacing modifier's material, lights inside lighting nothing,
# curved surfaces copied per placement): its -ab 0 previews
# of tests/data/octrees' instances.rad and mesh.rad against qsrpict's pictures: mean within 3%,
# clamped rRMS of 4x4 means within 0.12 (instances left out: 0.49 on instances.rad).
set -u
BIN=${QSR_BIN:?}; DATA=${QSR_DATA:?}
[ -x "$BIN/snapshot" ] || { echo "snapshot_instances: snapshot not built (QSR_SNAPSHOT=OFF)"; exit 0; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$DATA"/octrees/* "$tmp"/ && cd "$tmp" || exit 1
fail=0
for scene in instances mesh; do
	opts="-vf $scene.vf -x 96 -y 96"
	"$BIN/qsrpict" $opts -ps 1 -pj 0 -ab 0 -w- $scene.rad > q.hdr || { echo "FAIL $scene: qsrpict"; fail=1; continue; }
	rm -f s.hdr
	"$BIN/snapshot" $opts -o s.hdr $scene.rad 2> s.err || { echo "FAIL $scene: snapshot: $(cat s.err)"; fail=1; continue; }
	grep -q "not drawn" s.err && { echo "FAIL $scene: $(cat s.err)"; fail=1; }
	if out=$("$BIN/pcompare" -m 0.03 -c 0.12 q.hdr s.hdr); then
		echo "ok   $scene: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		echo "FAIL $scene: $(echo "$out" | tr '\n' ' ')"; fail=1
	fi
done
exit $fail
