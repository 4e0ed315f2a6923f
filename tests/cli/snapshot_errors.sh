#!/bin/bash
# snapshot_errors.sh: snapshot's bad input from the command line: no GL context, empty scene,
# unknown and unsupported types, bad options, an existing output (never written over), and a
# view that sees nothing (a warning, not a silent black guide).
set -u
. "$(dirname "$0")/lib/snapshot_test.sh"

# No GL 4.5 core context (softpipe offers 3.3 only): a system error, exit 2.
GALLIUM_DRIVER=softpipe expect 2 'snapshot: fatal - cannot create an OpenGL 4.5 core context with OSMesa (GALLIUM_DRIVER=softpipe): the driver does not offer it (llvmpipe does; softpipe does not)' $s -vf cornell.vf -x 32 -y 32 cornell.rad

printf '# only a material\nvoid plastic m 0 0 5 .5 .5 .5 0 0\n' > empty.rad
expect 1 'snapshot: fatal - empty scene: no surfaces in empty.rad' $s empty.rad
: > blank.rad
expect 1 'snapshot: fatal - empty scene: no surfaces in blank.rad (standard input)' $s blank.rad - < /dev/null
printf 'void plasic m 0 0 5 1 1 1 0 0\n' > unknown.rad
expect 1 'snapshot: fatal - unknown.rad:1: unknown type "plasic" (did you mean "plastic"?)' $s unknown.rad
printf 'void plastic m 0 0 5 .5 .5 .5 0 0\nvoid antimatter thing 1 m 0 0\n' > inst.rad
expect 1 'snapshot: fatal - inst.rad:2: antimatter "thing" is not drawn yet' $s inst.rad
expect 1 'snapshot: fatal - unknown option "-q"' $s -q cornell.rad
expect 1 'snapshot: fatal - bad view: illegal perspective view size' $s -vh 190 cornell.rad
expect 1 'snapshot: fatal - option -Es takes l (luminance), g (geometry) or lg, not "x"' $s -Es x cornell.rad
# -Eb is the edge map's bits; -Ed is qsrpict's refinement contrast, refused with a pointer to -Eb.
expect 1 'snapshot: fatal - option -Eb takes 8 or 32' $s -Eb 16 cornell.rad
expect 1 "snapshot: fatal - option -Ed is qsrpict's refinement contrast; snapshot's edge map bits are -Eb" $s -Ed 8 cornell.rad

# An existing output is never written over, and nothing is rendered.
echo keep > old.png
expect 1 'snapshot: fatal - output "old.png" exists; snapshot never writes over a file' $s -vf cornell.vf -E old.png cornell.rad
if [ "$(cat old.png)" = keep ]; then ok "old.png untouched"; else bad "old.png was changed"; fi

# A view that sees nothing: exit 0, the picture written, and two clear warnings.
$s -vp 278 273 -800 -vd 0 0 -1 -vu 0 1 0 -x 32 -y 32 -o away.hdr -E away.png cornell.rad 2> err.txt; rc=$?
if [ $rc -eq 0 ] && [ -s away.hdr ] && [ -s away.png ] &&
   grep -qx 'snapshot: warning - the view sees no surface: every pixel is background (check -vp and -vd)' err.txt &&
   grep -qx 'snapshot: warning - the edge map is empty: it would guide no samples' err.txt; then
	ok "a view that sees nothing warns"
else
	bad "view away: rc $rc, stderr '$(cat err.txt)'"
fi
# -w- silences warnings.
$s -w- -vp 278 273 -800 -vd 0 0 -1 -vu 0 1 0 -x 32 -y 32 -o away2.hdr cornell.rad 2> err.txt
if [ ! -s err.txt ]; then ok "-w- is quiet"; else bad "-w- printed '$(cat err.txt)'"; fi

exit $fail
