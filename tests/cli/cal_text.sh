#!/bin/bash
# cal_text.sh: the text patterns (brighttext, colortext, mixtext: inline text and a text file,
# uniform, squeezed and proportional spacing), the pattern mixtures (mixfunc, mixdata, mixpict)
# and colorpict against stock rpict's picture, pixel for pixel; a picture through OpenImageIO;
# one-line errors for missing files and wrong argument counts.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
ref="$data/reference/text"
cp "$ref"/* .
# The font (helvet.fnt) is stock's, read from ../shared/radiance-lib as a user's RAYPATH has it.
lib="${QSR_SRC:?}/../shared/radiance-lib"
[ -f "$lib/helvet.fnt" ] || { echo "skipped: no $lib/helvet.fnt (the shared Radiance library)"; exit 0; }
export RAYPATH=".:$lib"

if "$q" -vf text.vf -x 320 -y 160 -ab 0 -pj 0 -ps 1 text.rad > text.hdr 2> err.txt; then
	if out=$("$bin/pcompare" -m 0.001 -f 0.001 text_ab0_pj0.hdr text.hdr); then
		ok "text, mixtures and pictures as stock rpict: $(echo "$out" | tail -1)"
	else bad "text.rad differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
else bad "qsrpict text.rad: $(cat err.txt)"; fi
# The text matters: the glyphs moved by half a cell give another picture.
sed 's/^\t0.1 3.95 0$/\t0.265 3.95 0/' text.rad > moved.rad
"$q" -vf text.vf -x 320 -y 160 -ab 0 -pj 0 -ps 1 moved.rad > moved.hdr 2> err.txt
if ! "$bin/pcompare" -m 0.001 -f 0.02 text_ab0_pj0.hdr moved.hdr > /dev/null; then
	ok "moving the text changes the picture"; else bad "the moved text matches stock's picture"; fi

# colorpict of a binary PGM (through OpenImageIO): an integer format, decoded from sRGB to linear
# (128/255 -> 0.21586); one grey channel gives all three.
pgm 4 4 128 > grey.pgm
printf 'void colorpict p\n7 red green blue grey.pgm . Px Py\n0\n0\np glow g\n0\n0\n4 1 1 1 0\n' > pgm.rad
printf 'g polygon s\n0\n0\n12 0 0 0 1 0 0 1 1 0 0 1 0\n' >> pgm.rad
v=$(echo '.5 .5 1 0 0 -1' | "$bin/qsrtrace" -h -ov -ab 0 pgm.rad 2> err.txt | awk '{ printf "%.5f %.5f %.5f", $1, $2, $3 }')
if [ "$v" = "0.21586 0.21586 0.21586" ]; then ok "colorpict of a PGM through OpenImageIO"
else bad "colorpict of a PGM: '$v' $(cat err.txt)"; fi

# A picture's PIXASPECT stretches its extent as stock's getpict(): 2x2 pixels of aspect 2 span
# 0..2 in v. Stock rtrace's values (oconv asp.rad; rtrace -h -ov), RGBE's half steps included.
printf '#?RADIANCE\nPIXASPECT=2\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n' > asp.hdr
printf '\200\000\000\201\000\200\000\201\000\000\200\201\200\200\200\201' >> asp.hdr
printf 'void colorpict c 7 red green blue asp.hdr . Px Py 0 0\nc glow g 0 0 4 1 1 1 0\n' > asp.rad
printf 'g polygon p 0 0 12 0 0 0 3 0 0 3 3 0 0 3 0\n' >> asp.rad
v=$(printf '0 2 1 0 0 -1\n1 2 1 0 0 -1\n0 1 1 0 0 -1\n' | "$bin/qsrtrace" -h -ov asp.rad 2> err.txt |
	awk '{ printf "%.6e %.6e %.6e|", $1, $2, $3 }')
want='1.003906e+00 3.906250e-03 3.906250e-03|3.906250e-03 1.003906e+00 3.906250e-03|5.039062e-01 3.906250e-03 5.039062e-01|'
if [ "$v" = "$want" ]; then ok "colorpict: PIXASPECT as stock"; else bad "PIXASPECT: '$v' $(cat err.txt)"; fi

# Errors: one line naming the record, then the file or the count.
case_err() { printf "$3" > "$2"; expect "$1" "qsrpict: fatal - $2:$4" $q -vf text.vf "$2"; }
case_err 2 nofont.rad 'void brighttext t\n3 nofont.fnt . Hi\n0\n11 0 0 0 1 0 0 0 -1 0 1 0\n' \
	'1: brighttext "t": cannot find font file "nofont.fnt"'
case_err 2 notext.rad 'void colortext t\n2 helvet.fnt none.txt\n0\n15 0 0 0 1 0 0 0 -1 0 1 1 1 0 0 0\n' \
	'1: colortext "t": cannot find text file "none.txt"'
printf '65 2\n1 x\n' > bad.fnt
case_err 1 badfont.rad 'void brighttext t\n3 bad.fnt . Hi\n0\n11 0 0 0 1 0 0 0 -1 0 1 0\n' \
	"1: brighttext \"t\": bad.fnt:2: non-integer \"x\""
case_err 1 fewreal.rad 'void brighttext t\n3 helvet.fnt . Hi\n0\n10 0 0 0 1 0 0 0 -1 0 1\n' \
	'1: brighttext "t": wrong number of real arguments (10, expected at least 11)'
case_err 1 fewcol.rad 'void colortext t\n3 helvet.fnt . Hi\n0\n14 0 0 0 1 0 0 0 -1 0 1 1 1 0 0\n' \
	'1: colortext "t": wrong number of real arguments (14, expected at least 15)'
case_err 1 fewstr.rad 'void mixtext t\n3 void void helvet.fnt\n0\n9 0 0 0 1 0 0 0 -1 0\n' \
	'1: mixtext "t": wrong number of string arguments (3, expected at least 4)'
case_err 1 vectors.rad 'void brighttext t\n3 helvet.fnt . Hi\n0\n11 0 0 0 1 0 0 2 0 0 1 0\n' \
	'1: brighttext "t": illegal motion vector'
case_err 1 nomod.rad 'void mixfunc t\n4 void nothere .5 .\n0\n0\n' \
	'1: mixfunc "t": undefined modifier "nothere"'
case_err 1 matmix.rad 'void plastic w\n0\n0\n5 1 1 1 0 0\nvoid brightfunc p\n2 1 .\n0\n0\nvoid mixtext t\n5 w p helvet.fnt . Hi\n0\n9 0 0 0 1 0 0 0 -1 0\n' \
	'9: mixtext "t": modifier "w" is a material, the other side a pattern (a mixture mixes two materials or two patterns)'
case_err 1 fewmix.rad 'void mixfunc t\n3 void void .5\n0\n0\n' '1: mixfunc "t": too few string arguments'
case_err 1 fewdata.rad 'void mixdata t\n5 void void noop ramp.dat .\n0\n0\n' \
	'1: mixdata "t": data file "ramp.dat" has 1 dimensions, the pattern gives 0 coordinates'
case_err 2 nopict.rad 'void colorpict t\n7 red green blue none.hdr . Px Py\n0\n0\n' \
	'1: colorpict "t": cannot find picture file "none.hdr"'
case_err 1 coords.rad 'void mixpict t\n6 void void grey grad.hdr . Px\n0\n0\n' \
	'1: mixpict "t": wrong number of picture coordinates (1, expected 2)'
printf 'not a picture\n' > junk.png
case_err 1 junk.rad 'void colorpict t\n7 red green blue junk.png . Px Py\n0\n0\n' \
	"1: colorpict \"t\": cannot read picture file \"junk.png\" (Not a PNG file)"
head -c 60 grad.hdr > trunc.hdr
case_err 1 trunc.rad 'void colorpict t\n7 red green blue trunc.hdr . Px Py\n0\n0\n' \
	'1: colorpict "t": trunc.hdr: truncated header'
pgm 1 4 10 > thin.pgm
case_err 1 thin.rad 'void colorpict t\n7 red green blue thin.pgm . Px Py\n0\n0\n' \
	"1: colorpict \"t\": thin.pgm: a picture pattern needs at least 2x2 pixels (1x4)"
exit $fail
