#!/bin/bash
# small_sources.sh: light sources smaller than the sampling spacing (a gensky sun in a fisheye,
# small spheres, a polygon, a ring, a cylinder and a spotlight) against stock rpict's pictures of
# tests/data/reference/small_sources (its README has the commands). Stock paints such sources in
# after sampling; without that the sun's pixel shows only sky and the fisheye's mean is 60% low.
set -u
. "$(dirname "$0")/lib/reference_test.sh"
cd small_sources || exit 1
LV="-vtv -vp 0 -2 1 -vd 0 1 0 -vu 0 0 1 -vh 60 -vv 45 -x 160 -y 120 -pj 0 -ab 0"
DV="-vta -vp 0 0 1 -vd 0 0.7 0.7 -vu 0 0 1 -vh 180 -vv 180 -x 64 -y 64 -pj 0 -ab 0"
# name|scene|view|limits (-ps 4 also differs by rpict's quincunx grid, docs: -ps)
for spec in "daylight_ps1|daylight.rad|$DV -ps 1|-m 0.002 -r 0.01" "daylight_ps4|daylight.rad|$DV -ps 4|-m 0.002 -r 0.01" \
	"lamps_ps1|lamps.rad|$LV -ps 1|-m 0.005 -r 0.02" "lamps_ps4|lamps.rad|$LV -ps 4|-m 0.01 -r 0.08"; do
	IFS='|' read -r name scene view lim <<< "$spec"
	"$bin/qsrpict" $view -w- "$scene" > "$tmp/$name.hdr" 2> "$tmp/$name.err" || { echo "FAIL $name: $(cat "$tmp/$name.err")"; fail=1; continue; }
	if out=$("$bin/pcompare" $lim "$name.hdr" "$tmp/$name.hdr"); then
		echo "ok   $name: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		echo "FAIL $name ($lim): $(echo "$out" | tr '\n' ' ')"; fail=1
	fi
done
# -dv- hides sources: nothing is painted (the fisheye is then the sky alone, its mean far lower).
"$bin/qsrpict" $DV -ps 1 -dv- -w- daylight.rad > "$tmp/dv.hdr" 2>/dev/null
if "$bin/pcompare" -m 0.1 daylight_ps1.hdr "$tmp/dv.hdr" > /dev/null 2>&1; then
	echo "FAIL -dv-: the sun is still painted"; fail=1
else
	echo "ok   -dv- paints no source"
fi
# A sun in the picture's top row, alone in the scene: painted (stock leaves that row out), and the
# picture is not reported black.
printf 'void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 0.02 1 0.1655 0.5\n' > "$tmp/top.rad"
"$bin/qsrpict" -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 20 -vv 20 -x 16 -y 16 -pj 0 -ps 1 "$tmp/top.rad" > "$tmp/top.hdr" 2> "$tmp/top.err"
mean=$("$bin/pcompare" "$tmp/top.hdr" "$tmp/top.hdr" 2>&1 | awk '/^ref mean/ { print $4 }')
if [ -s "$tmp/top.err" ] || ! awk -v m="$mean" 'BEGIN { exit !(m > 10) }'; then
	echo "FAIL top row: $(cat "$tmp/top.err")"; fail=1
else
	echo "ok   a sun in the top row is painted, without a black-picture warning"
fi
exit $fail
