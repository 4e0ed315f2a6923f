#!/bin/bash
# mat_wgmdf.sh: Radiance's own regression scene wgmdf (../shared/radiance-tests, WGMDfunc with
# patterns, a texture, inherit and void modifiers) against the suite's reference picture
# ref/wgmdf_def.hdr (128x128, stock rpict at 2048x2048 reduced by pfilt), with the reference's own
# options but for these, which CI cannot afford or which do not apply:
#   -x 256 -y 256 (not 2048), compared after 2x2 box averaging to 128x128 (the suite's pfilt
#   reduction blurs more: it lowers the full-resolution rRMS, not the means);
#   -ad 512 -as 128 -aa .1 (not -ad 3000 -as 1000 -aa .07), no -af file;
#   no -ms (mist sampling: the scene has no mist).
# Measured here (shared machine, 2 threads): qsrpict 31 user-s, stock rpict 6.1 19 user-s for
# the same command. Against the reference, stock: means -0.76% -0.31% -0.40%, rrms4 0.042, rrms
# 0.131; qsrpict: -0.71% -0.01% -0.10%, rrms4 0.043, rrms 0.132. The test asks what stock meets:
# means within 2% per channel, rrms4 (4x4 block means) within 10%, rrms within 20%.
# First, per pixel at -ab 0 -ss 0 (nothing random left) against stock rpict's picture
# (tests/data/reference/funcmat/wgmdf_ab0.hdr, made by make-reference.sh there).
set -u
bin=${QSR_BIN:?}; src=${QSR_SRC:?}; data=${QSR_DATA:?}
suite="$src/../shared/radiance-tests"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
if [ ! -f "$suite/ref/wgmdf_def.hdr" ]; then
	echo "skipped: Radiance's regression suite is not at $suite (see its ABOUT.md)"; exit 0
fi
cd "$suite" || exit 1
unset RAYPATH
scene="basic.mat diorama_walls.rad closed_end.rad front_cap.rad ringlight.rad gymbal2.rad"
view="-vp -2.60899 4.62728 2.52391 -vd -1.11057 -1.64932 -1.10768 -vh 46.6777 -vv 46.6777"
if "$bin/qsrpict" $view -x 96 -y 96 -ab 0 -av 0.011 0.011 0.011 -pj 0 -ps 1 -ss 0 $scene \
	> "$tmp/ab0.hdr" 2> "$tmp/err.txt"; then
	if out=$("$bin/pcompare" -m 0.001 -r 0.002 -f 0.005 "$data/reference/funcmat/wgmdf_ab0.hdr" "$tmp/ab0.hdr"); then
		ok "wgmdf at -ab 0 as stock rpict: $(echo "$out" | tail -1)"
	else bad "wgmdf at -ab 0 differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
else bad "qsrpict wgmdf -ab 0: $(cat "$tmp/err.txt")"; fi
opts="$view -x 256 -y 256 -dp 1024 -ar 98 -ds .3 -dt .1 -dc .5 -dr 1 -ss 1 -st .1 -ab 1 -aa .1 -ad 1536
	-as 392 -av 0.011 0.011 0.011 -lr 8 -lw 1e-4 -u+ -st .02 -ss 32 -lw 1e-6 -lr -8
	-ad 512 -as 128 -aa .1 -ps 4 -pt .08 -n 2"
if "$bin/qsrpict" $opts $scene > "$tmp/wgmdf.hdr" 2> "$tmp/err.txt"; then
	if out=$("$bin/pcompare" -a -u -m 0.02 -r 0.1 -f 0.2 ref/wgmdf_def.hdr "$tmp/wgmdf.hdr"); then
		ok "wgmdf as the suite's reference: $(echo "$out" | sed -n 3,4p | tr '\n' ' ')"
	else bad "wgmdf differs from the reference: $(echo "$out" | tr '\n' ' ')"; fi
else bad "qsrpict wgmdf: $(cat "$tmp/err.txt")"; fi
exit $fail
