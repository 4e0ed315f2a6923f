#!/bin/bash
# cal_patterns.sh: patterns written in the function language, end to end: a gensky-style sky
# (brightfunc skybr over skybright.cal on glow sources) seen by qsrtrace as stock rtrace sees it,
# every material family under patterns as stock rpict renders it, .cal files found in the current
# folder and on RAYPATH, and one-line errors naming the record.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
t="$bin/qsrtrace"

# A sky in gensky's form (sun, sky and ground), with qsr's own rayinit.cal and skybright.cal.
cat > sky.rad <<'RAD'
void light solar
0
0
3 6.12e+06 6.12e+06 6.12e+06
solar source sun
0
0
4 0.587474 -0.550104 0.593532 0.5
void brightfunc skyfunc
2 skybr skybright.cal
0
7 1 9.93e+00 2.07e+01 7.07e-01 0.587474 -0.550104 0.593532
skyfunc glow skyglow
0
0
4 .9 .9 1.15 0
skyglow source sky
0
0
4 0 0 1 180
skyfunc glow groundglow
0
0
4 1.4 .9 .6 0
groundglow source ground
0
0
4 0 0 -1 180
RAD
printf '0 0 0 0 0 1\n0 0 0 0.3 -0.5 0.4\n0 0 0 -0.2 0.7 -0.3\n0 0 0 1 0 0.005\n0 0 0 -1 -1 0.2\n0 0 0 0.587474 -0.550104 0.593532\n' > rays
# Stock Radiance 6.1: oconv sky.rad > sky.oct; rtrace -h -ov -ab 0 sky.oct < rays (stock's own
# rayinit.cal and skybright.cal on RAYPATH).
cat > stock.txt <<'TXT'
5.791218e+00 5.791218e+00 7.399889e+00
3.480421e+01 3.480421e+01 4.447205e+01
2.897959e+01 1.862973e+01 1.241982e+01
2.001243e+01 2.001243e+01 2.557143e+01
1.196634e+01 1.196634e+01 1.529032e+01
6.120000e+06 6.120000e+06 6.120000e+06
TXT
if "$t" -h -ov -ab 0 sky.rad < rays > ours.txt 2> err.txt; then
	if paste ours.txt stock.txt | awk '{ for (i = 1; i <= 3; i++) { d = $i - $(i + 3); if (d < 0) d = -d;
		if (d > 2e-6 * $(i + 3)) exit 1 } } END { exit NR != 6 }'; then
		ok "gensky sky: sky, ground and sun radiance as stock rtrace"
	else bad "sky radiance differs from stock: $(paste ours.txt stock.txt)"; fi
else bad "qsrtrace sky.rad: $(cat err.txt)"; fi

# Every material family under patterns, against stock rpict's picture (per pixel: -pj 0 -ps 1).
ref="$data/reference/patterns"
if "$q" -vp 0 -7 3 -vd 0 1 -0.35 -vh 55 -vv 45 -x 160 -y 120 -ab 0 -pj 0 -ps 1 "$ref/patterns.rad" > pat.hdr 2> err.txt; then
	if out=$("$bin/pcompare" -m 0.01 -r 0.01 "$ref/patterns_ab0_pj0.hdr" pat.hdr); then
		ok "patterns on every material family as stock rpict: $(echo "$out" | tail -1)"
	else bad "patterns picture differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
else bad "qsrpict patterns.rad: $(cat err.txt)"; fi

# A .cal file in the current folder, then the same name on RAYPATH (which replaces '.').
printf 'level = 3;\n' > lev.cal
printf 'void brightfunc lev\n2 level lev.cal\n0\n0\nlev glow g\n0\n0\n4 1 1 1 0\ng source s\n0\n0\n4 0 0 1 180\n' > lev.rad
v=$(echo '0 0 0 0 0 1' | "$t" -h -ov -ab 0 lev.rad 2>&1 | awk '{ print $1 + 0 }')
if [ "$v" = 3 ]; then ok ".cal file in the current folder"; else bad "lev.cal in .: got '$v'"; fi
mkdir -p calpath && printf 'level = 7;\n' > calpath/lev.cal
v=$(echo '0 0 0 0 0 1' | RAYPATH="$tmp/calpath" "$t" -h -ov -ab 0 lev.rad 2>&1 | awk '{ print $1 + 0 }')
if [ "$v" = 7 ]; then ok ".cal file on RAYPATH"; else bad "lev.cal on RAYPATH: got '$v'"; fi

# Errors: one line naming the scene record, then the place in the expression or the .cal file.
expect() {
	local want=$1 msg=$2; shift 2
	"$@" > out.hdr 2> err.txt; local rc=$?
	local got; got=$(cat err.txt)
	if [ $rc -eq "$want" ] && [ "$got" = "$msg" ] && [ ! -s out.hdr ]; then ok "$msg"; else bad "$* -> rc $rc, stderr '$got' (want $want '$msg')"; fi
}
printf 'void brightfunc p\n2 nothere .\n0\n0\n' > undef.rad
expect 1 'qsrpict: fatal - undef.rad:1: brightfunc "p": expression:1:1: undefined variable "nothere"' $q -vf cornell.vf undef.rad
printf 'bad = 1 +;\n' > bad.cal
printf 'void brightfunc p\n2 bad bad.cal\n0\n0\n' > badcal.rad
expect 1 'qsrpict: fatal - badcal.rad:1: brightfunc "p": bad.cal:1:10: unexpected character '"';'"'' $q -vf cornell.vf badcal.rad
printf 'void colorfunc p\n4 r g b none.cal\n0\n0\n' > nofile.rad
expect 2 'qsrpict: fatal - nofile.rad:1: colorfunc "p": cannot find function file "none.cal"' $q -vf cornell.vf nofile.rad
# An error met while rendering (a real argument the record lacks) names the record too.
printf 'void brightfunc p\n2 arg(2)*Px .\n0\n1 5\np glow g\n0\n0\n4 1 1 1 0\ng source s\n0\n0\n4 0 0 1 180\n' > noarg.rad
echo '0 0 0 0 0 1' | "$t" -h -ov -ab 0 noarg.rad > out.txt 2> err.txt; rc=$?
if [ $rc -eq 1 ] && [ "$(cat err.txt)" = 'qsrtrace: fatal - noarg.rad:1: brightfunc "p": expression:1:1: missing real argument 2' ]; then
	ok "run-time pattern error names the record"; else bad "run-time pattern error: rc $rc $(cat err.txt)"; fi
# A domain error while rendering gives 0 as in stock, and one warning line at the end.
printf 'void brightfunc p\n2 1+log(Dx-2) .\n0\n0\np glow g\n0\n0\n4 1 1 1 0\ng source s\n0\n0\n4 0 0 1 180\n' > dom.rad
v=$(printf '0 0 0 0 0 1\n0 0 0 0 0.1 1\n' | "$t" -h -ov -ab 0 dom.rad 2> err.txt | awk '{ s = s $1 + 0 " " } END { print s }')
want='qsrtrace: warning - 2 pattern evaluations met a domain error (0 was used); the first: dom.rad:1: brightfunc "p": log(): domain error'
if [ "$v" = "1 1 " ] && [ "$(cat err.txt)" = "$want" ]; then ok "domain error: 0 used, one warning"
else bad "domain error: values '$v', stderr '$(cat err.txt)'"; fi
"$q" -vp 0 0 0 -vd 0 0 1 -vu 0 1 0 -x 4 -y 4 -ab 0 dom.rad > dom.hdr 2> err.txt
if grep -q '^qsrpict: warning - [0-9]* pattern evaluations met a domain error (0 was used); the first: dom.rad:1: brightfunc "p": log(): domain error$' err.txt
then ok "qsrpict warns of the domain errors"; else bad "qsrpict domain warning: $(cat err.txt)"; fi
exit $fail
