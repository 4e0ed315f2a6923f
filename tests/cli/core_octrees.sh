#!/bin/bash
# core_octrees.sh: octrees made by stock oconv as the scene (qsrpict, qsrtrace, rad2pov, snapshot):
# frozen and unfrozen ones render exactly the pixels of their .rad files; instances and meshes
# against stock rpict's pictures; a one-line error and exit 1 for each kind of bad octree or mesh.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
oct="$data/octrees"
export RAYPATH=.

# same NAME A B: the pixel data of two pictures agree byte for byte
same() { if cmp -s <(body "$2") <(body "$3"); then ok "$1"; else bad "$1: pixels differ"; fi; }

# --- frozen twins of the reference scenes, from the reference folder (their !commands need genbox and xform)
(
	cd "$data/reference" || exit 1
	for s in box_plastic curved xform_alias; do
		"$q" -vf $s.vf -x 96 -y 96 -ps 1 -pj 0 -ab 0 $s.rad > "$tmp/$s.rad.hdr" &&
			"$q" -vf $s.vf -x 96 -y 96 -ps 1 -pj 0 -ab 0 "$oct/${s}_frozen.oct" > "$tmp/$s.oct.hdr" ||
			echo "FAIL $s: qsrpict failed"
	done
)
# xform_alias has coincident faces (its brackets' boxes share faces), decided by the same tree
# from either input (oconv_tree_test.cpp); a frozen octree keeps 31 bits of each real, so the
# shared faces' planes lie 3e-11 apart in the .rad and 3e-8 (the other way) in the octree, which
# stock's lower limit for a polygon hit (FTINY, 1e-6) makes the same: qsrpict's is that too.
for s in box_plastic curved xform_alias; do same "$s frozen octree = .rad" $s.rad.hdr $s.oct.hdr; done

# --- the Cornell box: unfrozen (its scene file is found in the current folder, as stock) and frozen
(
	cd "$data/reference/cornell" || exit 1
	for f in cornell.rad "$oct/cornell.oct" "$oct/cornell_frozen.oct"; do
		"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -pj 0 -ab 1 "$f" > "$tmp/$(basename "$f").hdr" 2> /dev/null
	done
)
same "cornell.oct (unfrozen) = cornell.rad" cornell.rad.hdr cornell.oct.hdr
same "cornell_frozen.oct = cornell.rad" cornell.rad.hdr cornell_frozen.oct.hdr

# --- qsrtrace, rad2pov and snapshot take the octree where they take scene files
rays="278 273 -800 0 0 1
278 273 -800 0.2 0.1 1"
a=$(cd "$data/reference/cornell" && echo "$rays" | "$bin/qsrtrace" -h -ab 1 cornell.rad 2>/dev/null)
b=$(cd "$data/reference/cornell" && echo "$rays" | "$bin/qsrtrace" -h -ab 1 "$oct/cornell_frozen.oct" 2>/dev/null)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "qsrtrace: frozen octree = .rad" || bad "qsrtrace: '$a' vs '$b'"
(cd "$data/reference/cornell" && "$bin/rad2pov" cornell.rad > "$tmp/a.pov" 2>/dev/null && "$bin/rad2pov" "$oct/cornell_frozen.oct" > "$tmp/b.pov" 2>/dev/null)
# (the frozen octree's reals carry 31 bits: the numbers differ in their last digits)
if [ -s a.pov ] && [ "$(grep -c '^object' a.pov)" = "$(grep -c '^object' b.pov)" ] &&
	[ "$(grep -c '^light_source' a.pov)" = "$(grep -c '^light_source' b.pov)" ]; then ok "rad2pov: frozen octree"; else bad "rad2pov: octree and .rad differ"; fi
if [ -x "$bin/snapshot" ]; then
	(cd "$data/reference/cornell" && "$bin/snapshot" -w- -vf cornell.vf -x 48 -y 48 cornell.rad > "$tmp/sa.hdr" 2>/dev/null &&
		"$bin/snapshot" -w- -vf cornell.vf -x 48 -y 48 "$oct/cornell_frozen.oct" > "$tmp/sb.hdr" 2>/dev/null)
	same "snapshot: frozen octree = .rad" sa.hdr sb.hdr
fi

# --- instances and meshes against stock rpict (256x256 -ps 1 -pj 0). Two spots in instances.rad
# have coincident surfaces (inst_d's plate on the floor, inst_e's plate on its box): stock's
# choice follows its octree's voxel order and its tie rules, which qsrpict follows (docs/octrees.md);
# before, they alone held the pictures' rRMS4 at 0.14. At -ab 1 the limit is above stock's own
# noise: stock against itself with -u+ (another random sequence) gives means within 0.08% and
# rRMS4 0.034.
cmpstock() { # NAME LIMITS STOCK TEST
	if out=$("$bin/pcompare" $2 "$3" "$4"); then ok "$1: $(echo "$out" | tail -2 | tr '\n' ' ')"; else bad "$1 ($2): $(echo "$out" | tr '\n' ' ')"; fi
}
for ab in 0 1; do
	(cd "$oct" && "$q" -vf instances.vf -x 256 -y 256 -ps 1 -pj 0 -ab $ab instances.oct) > inst$ab.hdr
	cmpstock "instances -ab $ab" "-m 0.01 -r 0.05" "$oct/instances_ab${ab}_pj0.hdr" inst$ab.hdr
done
# Given as its scene file, instances.rad has no tree of its own: qsrpict builds the one oconv
# would (oconv_tree.h), so its ties, and so its pixels, are those of its octree (before: rRMS4
# 0.093 against stock, inst_d's plate showing where stock's floor does).
(cd "$oct" && "$q" -vf instances.vf -x 256 -y 256 -ps 1 -pj 0 -ab 0 instances.rad) > instrad0.hdr
same "instances.rad = instances.oct (-ab 0)" instrad0.hdr inst0.hdr
cmpstock "instances.rad -ab 0" "-m 0.01 -r 0.05" "$oct/instances_ab0_pj0.hdr" instrad0.hdr
for m in mesh.oct mesh_frozen.oct mesh.rad; do
	(cd "$oct" && "$q" -vf mesh.vf -x 256 -y 256 -ps 1 -pj 0 -ab 0 $m) > $m.hdr
	cmpstock "$m -ab 0" "-m 0.01 -r 0.05" "$oct/mesh_ab0_pj0.hdr" $m.hdr
done
# Smooth shading, per-face materials from obj2mesh -a, a replacing modifier, a faceted copy.
(cd "$oct" && "$q" -vf mesh.vf -x 256 -y 256 -ps 1 -pj 0 -ab 0 balls.oct) > balls.hdr
cmpstock "balls.oct -ab 0" "-m 0.01 -r 0.05" "$oct/balls_ab0_pj0.hdr" balls.hdr
# Antimatter: a bite out of a box showing the box's material, an invisible cut through a ball.
(cd "$oct" && "$q" -vf mesh.vf -x 256 -y 256 -ps 1 -pj 0 -ab 1 antimatter.rad) > anti.hdr
cmpstock "antimatter -ab 1" "-m 0.01 -r 0.05" "$oct/antimatter_ab1_pj0.hdr" anti.hdr
# Patterns inside: (u,v) stripes on meshes (Lu Lv), a checker and a texture in an octree's own
# frame, instanced scaled and turned, nested in another octree, and under a replacing modifier.
(cd "$oct" && "$q" -vf patinst.vf -x 128 -y 128 -ps 1 -pj 0 -ab 0 patinst.rad) > patinst.hdr
cmpstock "patterns inside instances and meshes -ab 0" "-m 0.01 -r 0.05" "$oct/patinst_ab0_pj0.hdr" patinst.hdr
# An unfrozen octree's scene files are also found beside it (instances.oct names instances.rad).
"$q" -vf "$oct/instances.vf" -x 64 -y 64 -ps 1 -pj 0 "$oct/instances.oct" > beside.hdr 2> err.txt && [ -s beside.hdr ] &&
	ok "scene file beside the octree" || bad "scene file beside the octree: $(cat err.txt)"

# --- bad input: one line naming the file, exit 1, nothing written
expect() {
	local want=$1 msg=$2; shift 2
	"$@" > out.hdr 2> err.txt; local rc=$?
	local got; got=$(cat err.txt)
	if [ $rc -eq "$want" ] && [ "$got" = "$msg" ] && [ ! -s out.hdr ]; then ok "$msg"; else bad "$* -> rc $rc, stderr '$got' (want $want '$msg')"; fi
}
head -c 1000 "$oct/cornell_frozen.oct" > trunc.oct
expect 1 'qsrpict: fatal - trunc.oct: truncated octree' $q trunc.oct
printf '#?RADIANCE\noconv x.rad\nFORMAT=Radiance_octree\n\n\001\057' > magic.oct
expect 1 'qsrpict: fatal - magic.oct: incompatible octree format (magic number 303)' $q magic.oct
sed 's/^FORMAT=Radiance_octree$/FORMAT=Radiance_mesh/' "$oct/cornell_frozen.oct" > format.oct
expect 1 'qsrpict: fatal - format.oct: not an octree (its header says FORMAT=Radiance_mesh)' $q format.oct
rm -f cornell.rad; mkdir lone && cp "$oct/cornell.oct" lone/unfrozen.oct
expect 1 'qsrpict: fatal - lone/unfrozen.oct: scene file "cornell.rad" named in the octree not found (here or beside the octree)' $q lone/unfrozen.oct
printf 'void plastic m\n0\n0\n5 .5 .5 .5 0 0\n\nm instance lost\n1 nothere.oct\n0\n0\n' > lost.rad
expect 1 'qsrpict: fatal - lost.rad:6: instance "lost": cannot find octree file "nothere.oct" (as named, on RAYPATH, or beside lost.rad)' $q lost.rad
# self.oct: unfrozen, naming self.rad, whose one object is an instance of self.oct
printf '#?RADIANCE\noconv self.rad\nFORMAT=Radiance_octree\n\n\001\037-1\000-1\000-1\0002\000self.rad\000\000\000\000\000\001\001\000\000\000\001\000\000\000\000' > self.oct
printf 'void instance me\n1 self.oct\n0\n0\n' > self.rad
expect 1 'qsrpict: fatal - self.rad:1: instance "me": "self.oct" contains itself (an instance nested in itself)' $q self.oct
printf 'void instance notoct\n1 self.rad\n0\n0\n' > notoct.rad
expect 1 'qsrpict: fatal - self.rad: not an octree (an instance places an octree made by oconv)' $q notoct.rad
head -c 20000 "$oct/cab.rtm" > trunc.rtm
printf 'void plastic p\n0\n0\n5 .5 .5 .5 0 0\np mesh m\n1 trunc.rtm\n0\n0\n' > trunc_mesh.rad
expect 1 'qsrpict: fatal - trunc.rtm: truncated mesh file' $q trunc_mesh.rad
# tri.rtm: one patch of three vertices and one triangle whose third vertex is V
tri() {
	printf '#?RADIANCE\nFORMAT=Radiance_tmesh\n\n\001\103-1\000-1\000-1\0004\000'
	head -c 21 /dev/zero # (u,v) limits (four zero reals) and an empty octree
	printf '\000\377\000\000\000\001\001\000\003'
	printf '\000\000\000\000\000\000\000\000\000\000\000\000\200\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\200\000\000\000\000\000\000\000'
	printf "\\000\\001\\000\\001\\$1\\000\\000\\377\\377\\000\\000\\000\\000"
}
tri 002 > tri.rtm; tri 005 > range.rtm
printf 'void plastic p\n0\n0\n5 .5 .5 .5 0 0\np mesh m\n1 range.rtm\n0\n0\n' > range.rad
expect 1 'qsrpict: fatal - range.rtm: patch 0: triangle vertex index 5 out of range' $q range.rad
sed 's/range.rtm/tri.rtm/' range.rad > tri.rad
"$q" -vp 1 1 5 -vd 0 0 -1 -vu 0 1 0 -x 8 -y 8 tri.rad > tri.hdr 2> err.txt && [ -s tri.hdr ] && ok "the same mesh in range renders" || bad "tri.rtm: $(cat err.txt)"
printf 'void mesh bare\n1 tri.rtm\n0\n0\n' > bare.rad
expect 1 'qsrpict: fatal - bare.rad:1: mesh "bare": the mesh has faces without a material and the modifier is void' $q bare.rad
# patface.rtm: uvgrid.obj with "usemtl uvc", the pattern in uvmat.rad (obj2mesh -a uvmat.rad)
cp "$oct/patface.rtm" "$oct/uvpat.cal" . && printf 'void mesh pf\n1 patface.rtm\n0\n0\n' > patface.rad
expect 1 'qsrpict: fatal - patface.rtm: face material "uvc" is not a material' $q patface.rad
cp "$oct/antimatter.rad" .
expect 1 'rad2pov: fatal - antimatter.rad:36: antimatter "bite" is not converted yet' "$bin/rad2pov" antimatter.rad
exit $fail
