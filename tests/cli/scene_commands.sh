#!/bin/bash
# scene_commands.sh: a scene's "!genbox ... | xform ..." commands run in qsrpict's process
# (rt::genbox, rt::xform) give the same scene as the shell running the tools, and a failing one
# still fails with the tool's own message and the shell's exit status.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
cat > light.rad <<'R'
void light bright 0 0 3 50 50 50
bright sphere lamp 0 0 4 1.5 1.5 2.5 0.3
void plastic grey 0 0 5 .6 .6 .6 0 0
R
# The same boxes, once as plain pipelines (run in the process) and once through "cat", which
# only the shell can run.
for k in 0 1 2 3; do
	echo "!genbox grey box$k 0.4 0.3 0.5 -r 0.05 -n 4 | xform -n b$k -rz $((20 * k)) -t $k.2 0.5 0"
	echo "!genbox grey wall$k 0.05 2 1 -b 0.01 | xform -t $k -1 0 -a 2 -t 0 0 1.1"
done > fast.rad
sed 's/ | xform/ | cat | xform/' fast.rad > shell.rad
V="-vf cornell.vf -vp 1.5 -4 1.5 -vd 0 1 0 -vu 0 0 1 -vh 60 -vv 60 -x 64 -y 64 -pj 0 -ps 1 -w-"
"$q" $V light.rad fast.rad > fast.hdr 2> fast.err || bad "plain pipelines: $(cat fast.err)"
"$q" $V light.rad shell.rad > shell.hdr 2> shell.err || bad "through the shell: $(cat shell.err)"
[ -s fast.hdr ] && cmp -s <(body fast.hdr) <(body shell.hdr) && ok "in the process: the shell's scene, pixel for pixel" ||
	bad "in-process commands changed the picture"
[ "$(body fast.hdr | od -A n -t u1 | tr -s ' ' '\n' | sort -u | wc -l)" -gt 10 ] && ok "the boxes are in the picture" ||
	bad "a black picture"
# The words as the tools get them: the same text, also from inside xform (a !command in its input
# runs in the same process).
"$bin/genbox" grey box 1 2 3 -r 0.1 -n 4 | "$bin/xform" -n b -rz 30 -t 1 2 3 > tools.txt
printf '!genbox grey box 1 2 3 -r 0.1 -n 4 | xform -n b -rz 30 -t 1 2 3\n' > one.rad
"$bin/xform" one.rad > expanded.txt 2> /dev/null
grep -v '^# xform$' expanded.txt > e.txt
[ -s tools.txt ] && diff -q tools.txt e.txt > /dev/null && ok "xform expands the same command to the same text" ||
	bad "expansion differs: $(diff tools.txt e.txt | head -3)"
# Failing: the tool's message and the shell's exit status (xform's, the pipeline's last).
printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\n!genbox grey box 1 2\n' > bad1.rad
out=$("$q" $V light.rad bad1.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q '^genbox: fatal - too few arguments' &&
	echo "$out" | grep -q '^qsrpict: fatal - bad1.rad:2: command failed (exit status 1): genbox grey box 1 2$' &&
	ok "a failing genbox: its message, then the command" || bad "rc $rc: $out"
printf '!genbox grey box 1 2 3 | xform -t 1 2\n' > bad2.rad
out=$("$q" $V light.rad bad2.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q '^xform: fatal - ' &&
	echo "$out" | grep -q '^qsrpict: fatal - bad2.rad:1: command failed (exit status 1): genbox grey box 1 2 3 | xform -t 1 2$' &&
	ok "a failing xform: its message, then the command" || bad "rc $rc: $out"
exit $fail
