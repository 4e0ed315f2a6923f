#!/bin/bash
# mat_func.sh: the function materials (plasfunc, metfunc, transfunc, plasdata, metdata, transdata,
# BRTDfunc, plastic2, metal2, trans2, ashik2) in one scene against stock rpict's pictures
# (tests/data/reference/funcmat, make-reference.sh there); one-line errors from qsrpict.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
cp "$data/reference/funcmat"/* .
unset RAYPATH
v="-vf funcmat.vf -x 120 -y 96"

# cmp NAME "OPTIONS" MEAN RRMS4 RRMS: against stock's NAME.hdr rendered with the same options.
cmp() {
	if "$q" $v $2 funcmat.rad > "q_$1.hdr" 2> err.txt; then
		if out=$("$bin/pcompare" -m "$3" -r "$4" -f "$5" "$1.hdr" "q_$1.hdr"); then
			ok "$1 as stock rpict: $(echo "$out" | tail -1)"
		else bad "$1 differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
	else bad "qsrpict $2: $(cat err.txt)"; fi
}
# Per pixel with no random choice left (-ss 0 samples along the lobes' axes, -st 1 leaves every
# rough lobe to the direct and ambient parts): the same picture as stock's.
cmp funcmat_ab0_st1 "-ab 0 -pj 0 -ps 1 -ss 0 -st 1" 0.001 0.002 0.005
# ashik2's sampled reflection stays random at -ss 0 (as in stock); the rest does not.
cmp funcmat_ab0_ss0 "-ab 0 -pj 0 -ps 1 -ss 0" 0.005 0.02 0.06
# Jittered pixels, sampled lobes and one ambient bounce: statistically the same (stock's own noise
# at these settings is about rrms4 0.09).
cmp funcmat_ab1 "-ab 1 -ad 256 -as 64 -aa .1 -ps 1" 0.02 0.2 0.6

# The materials matter: as plastic the picture is far from stock's.
sed -E 's/^void (plasfunc|metfunc|transfunc|plasdata|metdata|transdata|plastic2|metal2|trans2|ashik2) ([a-z0-9]+) .*/void plastic \2 0 0 5 .5 .5 .5 0 0/; s/^tint BRTDfunc bf .*/void plastic bf 0 0 5 .5 .5 .5 0 0/; /^0 10 /d' funcmat.rad > plain.rad
"$q" $v -ab 0 -pj 0 -ps 1 -ss 0 -st 1 plain.rad > plain.hdr 2> err.txt
if ! "$bin/pcompare" -m 0.02 -r 0.1 funcmat_ab0_st1.hdr plain.hdr > /dev/null; then
	ok "the function materials change the picture"; else bad "plastic in their place matches stock's picture"; fi

# Warnings after the render, once each (stock warns at every occurrence): a domain error in a
# function, an orientation vector along the normal with unequal roughnesses.
printf 'void light l 0 0 3 9 9 9\nl sphere s 0 0 4 0 0 3 .5\nvoid plasfunc m\n2 bad funcmat.cal\n0\n4 .5 .5 .5 .5\nvoid plastic2 p\n4 0 0 1 .\n0\n6 .5 .5 .5 .1 .1 .2\nm polygon f 0 0 12 -2 -2 0 2 -2 0 2 2 0 -2 2 0\np polygon g 0 0 12 -2 -2 .1 -2 -2 1 2 -2 1 2 -2 .1\n' > warn.rad
"$q" -vp 0 -5 3 -vd 0 1 -.6 -x 8 -y 8 -ab 0 warn.rad > warn.hdr 2> err.txt
if grep -q '^qsrpict: warning - [0-9]* function material evaluations* met a domain error (that part left out, as stock); the first: warn.rad:3: plasfunc "m"$' err.txt; then
	ok "a domain error in a material's function is warned of"; else bad "no domain error warning: $(cat err.txt)"; fi
printf 'void light l 0 0 3 9 9 9\nl sphere s 0 0 4 0 0 3 .5\nvoid plastic2 p\n4 0 0 1 .\n0\n6 .5 .5 .5 .1 .1 .2\np polygon f 0 0 12 -2 -2 0 2 -2 0 2 2 0 -2 2 0\n' > orient.rad
"$q" -vp 0 -5 3 -vd 0 1 -.6 -x 8 -y 8 -ab 0 orient.rad > orient.hdr 2> err.txt
if grep -q '^qsrpict: warning - [0-9]* orientation vectors* along the normal with unequal roughnesses (both made their mean, as stock); the first: orient.rad:3: plastic2 "p"$' err.txt; then
	ok "an orientation vector along the normal is warned of"; else bad "no orientation warning: $(cat err.txt)"; fi

# Errors: one line naming the record and the file. case STATUS FILE SCENE-TEXT MESSAGE-AFTER-FILE
case_err() { printf "$3" > "$2"; expect "$1" "qsrpict: fatal - $2:$4" $q -vf funcmat.vf "$2"; }
case_err 2 nocal.rad 'void plasfunc m\n2 phong none.cal\n0\n5 1 1 1 .1 10\n' \
	'1: plasfunc "m": cannot find function file "none.cal"'
case_err 1 nofn.rad 'void metfunc m\n2 phong2 funcmat.cal\n0\n5 1 1 1 .1 10\n' \
	'1: metfunc "m": expression:1:1: undefined function "phong2"'
case_err 2 nodat.rad 'void transdata m\n4 dscale none.dat funcmat.cal tcos\n0\n6 1 1 1 .1 .5 .5\n' \
	'1: transdata "m": cannot find data file "none.dat"'
case_err 1 few.rad 'void BRTDfunc m\n4 0 0 0 funcmat.cal\n0\n9 0 0 0 0 0 0 0 0 0\n' \
	'1: BRTDfunc "m": wrong number of string arguments (4, expected at least 10)'
case_err 1 reals.rad 'void trans2 m\n4 ux uy uz funcmat.cal\n0\n6 1 1 1 .1 .1 .1\n' \
	'1: trans2 "m": wrong number of real arguments (6, expected 8)'
case_err 1 bad_u.rad 'void ashik2 m\n4 ux uy Qz funcmat.cal\n0\n8 1 1 1 .1 .1 .1 10 10\n' \
	'1: ashik2 "m": expression:1:1: undefined variable "Qz"'
exit $fail
