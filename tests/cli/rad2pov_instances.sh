#!/bin/bash
# rad2pov_instances.sh: instances and meshes in the POV-Ray twin. Each octree or mesh file is
# declared once and placed by a matrix; a replacing modifier uses the file's shapes alone. The
# twins of tests/data/octrees' instances.rad (five instances of objects.oct, one overridden) and
# mesh.rad (two copies of cab.rtm) render in POV-Ray as qsrpict renders them: mean within 5%,
# clamped rRMS of 4x4 means within 0.15 (instances.rad with its instances left out: 0.49).
set -u
BIN=${QSR_BIN:?}; DATA=${QSR_DATA:?}
command -v povray >/dev/null || { echo "rad2pov_instances: povray (3.7) is not installed" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$DATA"/octrees/* "$tmp"/ && cd "$tmp" || exit 1
fail=0
bad() { echo "FAIL $*"; fail=1; }
for scene in instances mesh; do
	opts="-vf $scene.vf -x 96 -y 96"
	"$BIN/qsrpict" $opts -ps 1 -pj 0 -ab 0 -w- $scene.rad > q.hdr || { bad "$scene: qsrpict"; continue; }
	"$BIN/rad2pov" $opts -W $scene.ini $scene.rad > $scene.pov 2> $scene.err || { bad "$scene: rad2pov: $(cat $scene.err)"; continue; }
	[ -s $scene.err ] && bad "$scene: rad2pov warned: $(cat $scene.err)"
	povray $scene.ini +I$scene.pov +O$scene.hdr > pov.log 2>&1 || { bad "$scene: povray: $(tail -3 pov.log)"; continue; }
	if out=$("$BIN/pcompare" -m 0.05 -c 0.15 q.hdr $scene.hdr); then
		echo "ok   $scene: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		bad "$scene: $(echo "$out" | tr '\n' ' ')"
	fi
done
# objects.oct is placed five times: declared once with its materials, once as shapes only (the
# placement whose modifier replaces them), and used by five objects.
[ "$(grep -c '^#declare O[0-9]*_objects_oct = union' instances.pov)" = 1 ] &&
	[ "$(grep -c '^#declare S[0-9]*_objects_oct = union' instances.pov)" = 1 ] &&
	[ "$(grep -c '^object { [OS][0-9]*_objects_oct matrix' instances.pov)" = 5 ] &&
	grep -q '^object { S[0-9]*_objects_oct matrix .* material { M[0-9]*_override_blue }' instances.pov &&
	echo "ok   one declaration per file, five placements, the override's shapes" || bad "declarations: $(grep -c declare instances.pov)"
[ "$(grep -c '^#declare S[0-9]*_cab_rtm = union' mesh.pov)" = 1 ] && grep -q "mesh2 { vertex_vectors" mesh.pov && [ "$(grep -c '^object { S[0-9]*_cab_rtm' mesh.pov)" = 2 ] &&
	echo "ok   the mesh declared once, placed twice" || bad "mesh declarations"
exit $fail
