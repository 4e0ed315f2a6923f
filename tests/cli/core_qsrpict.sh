#!/bin/bash
# core_qsrpict.sh: qsrpict as a drop-in rpict: header, options, stdin and several scene files, -o that never
# clobbers, -r/-ro recovery, -vf from a picture, and a one-line error with exit status for each bad input.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"

# --- bad input: one line, tool, file and line, exit 1 (2 for system errors), nothing written
printf 'void plastic m\n0\n0\n5 .5 .5' > trunc.rad
expect 1 'qsrpict: fatal - trunc.rad:4: unexpected end of file (missing real argument of the record begun at line 1)' $q trunc.rad
printf 'void plasic m 0 0 5 1 1 1 0 0\n' > unknown.rad
expect 1 'qsrpict: fatal - unknown.rad:1: unknown type "plasic" (did you mean "plastic"?)' $q unknown.rad
printf 'void plastic m\n0\n0\n4 1 1 1 0\n' > count.rad
expect 1 'qsrpict: fatal - count.rad:1: plastic "m": wrong number of real arguments (4, expected 5)' $q count.rad
printf 'void plastic m\n0\n0\n5 1 1 one 0 0\n' > real.rad
expect 1 'qsrpict: fatal - real.rad:4: bad real argument "one" for plastic "m"' $q real.rad
printf '!xform missing_part.rad\n' > include.rad
"$q" include.rad > out.hdr 2> err.txt; rc=$?
if [ $rc -eq 1 ] && grep -q '^qsrpict: fatal - include.rad:1: command failed (exit status 2): xform missing_part.rad$' err.txt \
	&& [ ! -s out.hdr ]; then ok "missing include"; else bad "missing include: rc $rc $(cat err.txt)"; fi
printf '!exit 4\n' > command.rad
expect 1 'qsrpict: fatal - command.rad:1: command failed (exit status 4): exit 4' $q command.rad
expect 1 "qsrpict: fatal - command line error at '-bogus'" $q -bogus cornell.rad
expect 1 'qsrpict: fatal - bad integer "x" for option -ab' $q -ab x cornell.rad
expect 2 'qsrpict: fatal - cannot open scene file "nothere.rad": No such file or directory' $q nothere.rad
expect 1 'qsrpict: fatal - unknown view type "-vtq"' $q -vtq cornell.rad
printf 'void specfunc f 2 r . 0 0\n' > pattern.rad
expect 1 'qsrpict: fatal - pattern.rad:1: type "specfunc" (f) is not supported yet' $q pattern.rad
printf '#?RADIANCE\noconv cornell.rad\nFORMAT=Radiance_octree\n\n' > scene.oct
expect 1 'qsrpict: fatal - scene.oct: truncated octree' $q scene.oct

# -o never clobbers an existing file
echo keep > exists.hdr
expect 1 'qsrpict: fatal - output file "exists.hdr" exists (qsrpict never overwrites)' $q -o exists.hdr cornell.rad
[ "$(cat exists.hdr)" = keep ] && ok "existing -o file untouched" || bad "existing -o file was changed"

# --- a picture with a correct header; stock's getinfo/pvalue view of it
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- cornell.rad > a.hdr 2> err.txt || bad "render failed: $(cat err.txt)"
head -c 2000 a.hdr | grep -a -q '^#?RADIANCE$' && ok "magic" || bad "magic"
head -c 2000 a.hdr | grep -a -q '^qsrpict -vf cornell.vf -x 64 -y 64 -ps 1 -w-$' && ok "command line in header" || bad "command line"
head -c 2000 a.hdr | grep -a -q '^VIEW= -vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3 -vo 0 -va 0 -vs 0 -vl 0$' && ok "VIEW= line" || bad "VIEW= line"
head -c 2000 a.hdr | grep -a -q '^SOFTWARE= qsr ' && ok "SOFTWARE=" || bad "SOFTWARE="
head -c 2000 a.hdr | grep -a -q '^FORMAT=32-bit_rle_rgbe$' && ok "FORMAT=" || bad "FORMAT="
head -c 2000 a.hdr | grep -a -q '^-Y 64 +X 64$' && ok "resolution line" || bad "resolution line"
oiiotool --info a.hdr 2>/dev/null | grep -q '64 x  *64, 3 channel' && ok "OpenImageIO reads it" || bad "OpenImageIO cannot read it"

# a command line of exactly 128 characters: OpenImageIO 2.4 cannot read such a header line unless padded
errname=$(printf 'e%.0s' $(seq 103))
"$q" -x 8 -y 8 -w- -e $errname cornell.rad > long.hdr
[ "$(sed -n 2p long.hdr | awk '{print length($0)}')" -eq 129 ] || bad "128-character command line not written"
oiiotool --info long.hdr 2>/dev/null | grep -q '8 x  *8' && ok "128-character header line readable by OpenImageIO" || bad "OpenImageIO cannot read a 128-character header line"

# stdin and several scene files give the same picture as one file
body() { sed '1,/^$/d' "$1"; }
head -n 20 cornell.rad > part1.rad; tail -n +21 cornell.rad > part2.rad
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- part1.rad part2.rad > b.hdr
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- - < cornell.rad > c.hdr
cmp -s <(body a.hdr) <(body b.hdr) && ok "several scene files" || bad "several scene files differ"
cmp -s <(body a.hdr) <(body c.hdr) && ok "scene from stdin" || bad "scene from stdin differs"

# -vf from a picture's VIEW= line
"$q" -vf a.hdr -x 64 -y 64 -ps 1 -w- cornell.rad > d.hdr
cmp -s <(body a.hdr) <(body d.hdr) && ok "-vf picture.hdr" || bad "-vf picture.hdr differs"

# thread count does not change the pixels (also with -ps 4)
for n in 1 2 3; do "$q" -vf cornell.vf -x 64 -y 64 -n $n -w- cornell.rad > n$n.hdr; done
cmp -s <(body n1.hdr) <(body n2.hdr) && cmp -s <(body n1.hdr) <(body n3.hdr) && ok "-n 1/2/3 identical" || bad "-n changes pixels"

# recovery: cut a picture short, recover it with -r (to stdout) and -ro (in place)
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- -o full.hdr cornell.rad
size=$(stat -c %s full.hdr); head -c $((size / 2)) full.hdr > part.hdr; cp part.hdr part2.hdr
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- -r part.hdr cornell.rad > rec.hdr
cmp -s <(body full.hdr | tail -c +30) <(body rec.hdr | tail -c +30) && ok "-r recovers" || bad "-r result differs"
"$q" -vf cornell.vf -x 64 -y 64 -ps 1 -w- -ro part2.hdr cornell.rad
cmp -s <(body full.hdr | tail -c +30) <(body part2.hdr | tail -c +30) && ok "-ro recovers in place" || bad "-ro result differs"

# a selective run to a redirected stdout completes its RENDER_STATS= header line
"$q" -vf cornell.vf -x 64 -y 64 -w- -E a.hdr cornell.rad > sel.hdr
grep -a -q '^RENDER_STATS= [0-9]* rays, [0-9]* samples' sel.hdr && ok "RENDER_STATS= on redirected stdout" || bad "RENDER_STATS= left blank"

# -defaults, -version, -features
"$q" -defaults | grep -q '^-ab 0 ' && "$q" -defaults | grep -q '^-aa 0.200000' && ok "-defaults" || bad "-defaults"
"$q" -version | grep -q '^qsrpict ' && ok "-version" || bad "-version"
"$q" -features | grep -q 'AdaptiveShadowTesting' && ok "-features" || bad "-features"
# -t reports what was engaged
"$q" -vf cornell.vf -x 16 -y 16 -t 1 -w- cornell.rad 2> t.txt > /dev/null
grep -q 'no transmission, no ambient calculation' t.txt && grep -q ' rays, 100.00% after ' t.txt && ok "-t report" || bad "-t report: $(cat t.txt)"
# -t counts each traced pixel once: a uniform sky at -ps 4 traces the 33 x 33 grid of a 128x128
# picture (columns and rows 0, 4, ..., 124, 127), though chunks and bands share their edge lines.
printf 'void glow sky\n0\n0\n4 1 1 1 0\nsky source s\n0\n0\n4 0 0 1 360\n' > sky.rad
for n in 1 3; do
	"$q" -vp 0 0 0 -vd 0 1 0 -x 128 -y 128 -ps 4 -n $n -t 100 -w- sky.rad 2> sky.txt > /dev/null
	grep -q '^qsrpict: -ps 4: 1089 pixels traced (6.65% of pixels)' sky.txt && ok "-ps 4 traced-pixel count (-n $n)" ||
		bad "-ps 4 traced-pixel count (-n $n): $(grep traced sky.txt)"
done
exit $fail
