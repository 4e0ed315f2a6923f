#!/bin/bash
# make-reference.sh: stock rpict's pictures of tex.rad and tex_smooth.rad (stock Radiance on PATH,
# its library on RAYPATH after ".", e.g. RAYPATH=.:/path/to/radiance/lib). Run from this folder.
set -eu
for s in tex tex_smooth; do
	oconv $s.rad > $s.oct
	rpict -vf tex.vf -x 120 -y 100 -ab 0 -pj 0 -ps 1 $s.oct > ${s}_ab0_pj0.hdr
	rm $s.oct
done
oconv tex_refract.rad > tex_refract.oct
rpict -vf tex.vf -x 120 -y 100 -ab 0 -pj 0 -ps 1 tex_refract.oct > tex_refract_ab0_pj0.hdr
rm tex_refract.oct
