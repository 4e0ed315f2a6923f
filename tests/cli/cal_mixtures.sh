#!/bin/bash
# cal_mixtures.sh: mixtures of two materials (mixfunc over materials and void) and patterns in front
# of a material and of a mixture, against stock rpict's picture (tests/data/reference/mix: the
# same pixels, rRMS 0.0000 when made), and the one-line errors of what is not supported.
set -u
. "$(dirname "$0")/lib/reference_test.sh"
cd mix || exit 1
V="-vp 0 -6 2 -vd 0 1 -0.2 -vu 0 0 1 -vh 50 -vv 40 -x 160 -y 128 -pj 0 -ps 1 -ab 0"
if "$bin/qsrpict" $V -w- mix.rad > "$tmp/mix.hdr" 2> "$tmp/err" &&
	out=$("$bin/pcompare" -m 0.001 -f 0.001 mix_ab0.hdr "$tmp/mix.hdr"); then
	echo "ok   mixtures against stock: $(echo "$out" | tail -2 | tr '\n' ' ')"
else
	echo "FAIL mixtures: $(cat "$tmp/err") ${out:-}"; fail=1
fi
# Without the mixture the picture differs: the test can fail.
sed 's/^checker colorfunc/white colorfunc/' mix.rad > "$tmp/plain.rad"
"$bin/qsrpict" $V -w- "$tmp/plain.rad" > "$tmp/plain.hdr" 2>/dev/null
"$bin/pcompare" -m 0.01 mix_ab0.hdr "$tmp/plain.hdr" > /dev/null && { echo "FAIL the mixture changes nothing"; fail=1; }
expect() { # message, scene text
	local got
	printf '%s\n' "$2" > "$tmp/bad.rad"
	got=$("$bin/qsrpict" -vp 0 -6 2 -vd 0 1 0 -x 8 -y 8 "$tmp/bad.rad" 2>&1 >/dev/null)
	if [ $? -eq 1 ] && [ "$got" = "qsrpict: fatal - $tmp/bad.rad:$1" ]; then echo "ok   $1"; else echo "FAIL $1: $got"; fail=1; fi
}
expect '3: mixfunc "m": modifier "a" is a material, the other side a pattern (a mixture mixes two materials or two patterns)' \
	"void plastic a 0 0 5 .5 .5 .5 0 0
void brightfunc p 2 .5 . 0 0
void mixfunc m 4 a p .5 . 0 0"
expect '3: mixfunc "m": material "l" emits light: a mixture of light sources is not supported yet' \
	"void plastic a 0 0 5 .5 .5 .5 0 0
void light l 0 0 3 1 1 1
void mixfunc m 4 a l .5 . 0 0"
expect '2: mixfunc "m": undefined modifier "nothing"' \
	"void plastic a 0 0 5 .5 .5 .5 0 0
void mixfunc m 4 a nothing .5 . 0 0"
expect '3: mixfunc "m": a pattern in front of a mixture of materials ("p") is not supported yet' \
	"void plastic a 0 0 5 .5 .5 .5 0 0
void brightfunc p 2 .5 . 0 0
p mixfunc m 4 a void .5 . 0 0"
exit $fail
