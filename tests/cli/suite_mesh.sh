#!/bin/bash
# suite_mesh.sh: Radiance's regression scene `mesh` (18 copies of woman.rtm in two materials,
# placed by !xform arguments as oconv takes them) against its reference, ref/mesh_def.hdr, from
# ../shared/radiance-tests (skipped where that folder is absent). The reference's own rpict
# options (less -ms: no medium here; less -af) at 256x256 instead of 2048x2048, reduced to the
# reference's 128x128 as the suite's last pfilt (-r 1) and compared in radiance (its
# EXPOSURE undone). Stock rpict 6.1 at 256x256, reduced alike, is -1.9% off the reference's blue
# mean and has rRMS 0.21 of 4x4 block means (the reference's 2048x2048 averages its penumbras'
# jitter and the chrome's highlights away): the limits are the issue's 2% on the means and, for
# the blocks, stock's own figure with a margin.
set -u
bin=${QSR_BIN:?}; src=${QSR_SRC:?}
suite=${QSR_RADIANCE_TESTS:-$src/../shared/radiance-tests}
if [ ! -f "$suite/mesh.rif" ] || [ ! -f "$suite/woman.rtm" ] || [ ! -f "$suite/ref/mesh_def.hdr" ]; then
	echo "skipped: Radiance's test scenes not found in $suite"
	exit 0
fi
lib=$src/../shared/radiance-lib
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$suite" || exit 1
export RAYPATH=.${lib:+:$lib}
opts="-dp 512 -ar 49 -ds .2 -dj .9 -dt .1 -dc .5 -dr 1 -ss 1 -st .1 -ab 1 -aa .1 -ad 1536 -as 392
 -av 0.12 0.12 0.12 -lr 8 -lw 1e-4 -u+ -st .02 -ss 32 -ps 3 -pt .08 -ps 1 -pj 0"
fail=0
if "$bin/qsrpict" -vf inside.vf -x 256 -y 256 $opts basic.mat chrome.mat diorama_walls.rad closed_end.rad \
	front_cap.rad "!xform -n plainclothes -s 1.5 -rx 90 -rz -80 -t 1 0 0 -a 9 -rz 40 -i 1 -t -5 2.5 0 ./woman.rad" \
	"!xform -m chrome -n shiny -s 1.5 -rx 90 -rz -105 -t 1 0 0 -rz 20 -a 9 -rz 40 -i 1 -t -5 2.5 0 ./woman.rad" \
	rect_fixture.rad > "$tmp/mesh.hdr" 2> "$tmp/err"; then
	if out=$("$bin/pcompare" -g 1 -u -m 0.02 -r 0.25 ref/mesh_def.hdr "$tmp/mesh.hdr"); then
		echo "ok   mesh against ref/mesh_def.hdr: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		echo "FAIL mesh against ref/mesh_def.hdr: $(echo "$out" | tr '\n' ' ')"; fail=1
	fi
else
	echo "FAIL mesh: qsrpict failed: $(tail -1 "$tmp/err")"; fail=1
fi
exit $fail
