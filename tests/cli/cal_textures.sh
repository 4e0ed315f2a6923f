#!/bin/bash
# cal_textures.sh: texfunc and texdata (normal perturbations written in the function language) on
# plastic, metal, mirror and trans, with a transform and under a colorfunc, and on glass,
# dielectric and interface (tex_refract), against stock rpict's pictures; one-line errors naming
# the record and the file.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
ref="$data/reference/textures"
cp "$ref"/* .
unset RAYPATH

# Against stock (per pixel: -pj 0 -ps 1). tex_smooth has no sampled rays, so it agrees pixel for
# pixel, as does tex_refract (nothing sampled); tex's rough metal and diffuse-transmitting pane
# take random samples.
for c in "tex_smooth|0.01|0.01" "tex|0.02|0.10" "tex_refract|0.001|0.002"; do
	IFS='|' read -r s m r <<< "$c"
	if "$q" -vf tex.vf -x 120 -y 100 -ab 0 -pj 0 -ps 1 "$s.rad" > "$s.hdr" 2> err.txt; then
		if out=$("$bin/pcompare" -m "$m" -r "$r" "${s}_ab0_pj0.hdr" "$s.hdr"); then
			ok "$s.rad as stock rpict: $(echo "$out" | tail -1)"
		else bad "$s.rad differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
	else bad "qsrpict $s.rad: $(cat err.txt)"; fi
done
# The textures matter: without them the picture is far from stock's.
sed 's/^waves /void /; s/^waves_xf /void /; s/^bumps /void /' tex_smooth.rad > flat.rad
"$q" -vf tex.vf -x 120 -y 100 -ab 0 -pj 0 -ps 1 flat.rad > flat.hdr 2> err.txt
if ! "$bin/pcompare" -m 0.05 -r 0.3 tex_smooth_ab0_pj0.hdr flat.hdr > /dev/null; then
	ok "the textures change the picture"; else bad "the picture without textures matches stock's with them"; fi

# Errors: one line naming the record and the file. case STATUS FILE SCENE-TEXT MESSAGE-AFTER-FILE
case_err() { printf "$3" > "$2"; expect "$1" "qsrpict: fatal - $2:$4" $q -vf tex.vf "$2"; }
case_err 2 nocal.rad 'void texfunc t\n4 x y z none.cal\n0\n0\n' \
	'1: texfunc "t": cannot find function file "none.cal"'
case_err 2 nodat.rad 'void texdata t\n9 tx ty tz tx.dat nodat.dat tz.dat waves.cal Px Py\n0\n1 1\n' \
	'1: texdata "t": cannot find data file "nodat.dat"'
case_err 1 dims.rad 'void texdata t\n8 tx ty tz tx.dat ty.dat tz.dat waves.cal Px\n0\n1 1\n' \
	'1: texdata "t": data file "tx.dat" has 2 dimensions, the pattern gives 1 coordinates'
printf '2\n0 1 2\n0 1 2\n1 2\n3\n' > short.dat
case_err 1 short.rad 'void texdata t\n9 tx ty tz short.dat ty.dat tz.dat waves.cal Px Py\n0\n1 1\n' \
	'1: texdata "t": short.dat:6: unexpected end of file (expected data value)'
case_err 1 few.rad 'void texfunc t\n3 xpert ypert waves.cal\n0\n0\n' '1: texfunc "t": too few string arguments'
exit $fail
