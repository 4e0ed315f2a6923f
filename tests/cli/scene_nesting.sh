#!/bin/bash
# scene_nesting.sh: !commands nest at most 64 deep, in the process ("!cat self.rad") or through
# our xform ("!xform self.rad"), with the chain in the error; whatever a command starts dies with
# qsrpict: when the command ends, on a signal, and when qsrpict is killed outright.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 8 -y 8 -w-"
# Alive and not a zombie (an orphan's zombie may wait for a reaper that never comes).
alive() { [ -e "/proc/$1" ] && ! grep -q ') Z' "/proc/$1/stat" 2>/dev/null; }
await() { for _ in $(seq 100); do [ -s "$1" ] && return 0; sleep 0.1; done; return 1; }

echo '!cat self.rad' > self.rad
out=$(timeout 60 "$q" $V self.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - !commands nested more than 64 deep (does a file include itself?): self.rad:1: !cat self.rad, then its output:1: !cat self.rad (64 times)' ] &&
	ok "a scene that cats itself: the nesting limit, with the chain" || bad "!cat self: rc $rc: ${out:0:300}"

echo '!xform self.rad' > xself.rad
sed -i 's/self.rad/xself.rad/' xself.rad
out=$(timeout 120 "$q" $V xself.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && echo "$out" | head -n 1 | grep -qx 'xform: fatal - !commands nested more than 64 deep (does a file include itself?): xself.rad:1: !xform xself.rad (65 times)' &&
	[ "$(echo "$out" | tail -n 1)" = 'qsrpict: fatal - xself.rad:1: command failed (exit status 1): xform xself.rad' ] &&
	ok "a scene that xforms itself: the limit counts across the processes" || bad "!xform self: rc $rc: ${out:0:300}"
[ -z "$(pgrep -f 'xform xself.rad')" ] && ok "no xform of that chain is left" || bad "xforms left: $(pgrep -af 'xform xself.rad')"

# A deep chain of distinct files below the limit reads.
for k in $(seq 1 40); do echo "!xform -t 0 0 0 part$((k + 1)).rad" > part$k.rad; done
cp cornell.rad part41.rad
"$q" $V part1.rad > deep.hdr 2> deep.err && ok "a chain of 40 distinct files reads" || bad "40 deep: $(tail -n 2 deep.err)"

# A command that leaves something running, and qsrpict ended by SIGTERM while it reads.
cat > slow.sh <<'S'
sleep 300 &
echo $! > "$1"
wait
S
echo "!sh $tmp/slow.sh $tmp/term.pid" > term.rad
"$q" $V term.rad > /dev/null 2>&1 & qp=$!
await term.pid || bad "the slow command did not start"
kill -TERM $qp; wait $qp; rc=$?
sleep 0.3
[ $rc -eq 143 ] && ! alive "$(cat term.pid)" && ok "SIGTERM: qsrpict ends and takes the command's group with it" ||
	bad "SIGTERM: rc $rc, the command's child alive: $(alive "$(cat term.pid)" && echo yes)"
kill "$(cat term.pid)" 2>/dev/null

# Killed outright, through two xforms: each group's leader kills its group when its parent dies.
echo "!xform $tmp/k2.rad" > k1.rad
echo "!xform $tmp/k3.rad" > k2.rad
echo "!sh $tmp/slow.sh $tmp/kill.pid" > k3.rad
"$q" $V k1.rad > /dev/null 2>&1 & qp=$!
await kill.pid || bad "the chain did not start"
kill -KILL $qp; wait $qp 2>/dev/null
for _ in $(seq 30); do [ -z "$(pgrep -f "$tmp/k[23].rad")" ] && ! alive "$(cat kill.pid)" && break; sleep 0.1; done
[ -z "$(pgrep -f "$tmp/k[23].rad")" ] && ! alive "$(cat kill.pid)" && ok "SIGKILL: the xforms and the command's child die too" ||
	bad "SIGKILL: left $(pgrep -af "$tmp/"), child alive: $(alive "$(cat kill.pid)" && echo yes)"
kill "$(cat kill.pid)" 2>/dev/null

# A command that ends normally but leaves a process behind (its output closed): it is killed.
echo "!sh -c 'sleep 300 > /dev/null & echo \$! > $tmp/left.pid; cat $tmp/cornell.rad'" > left.rad
"$q" $V left.rad > left.hdr 2> left.err || bad "left: $(cat left.err)"
sleep 0.2
[ -s left.pid ] && ! alive "$(cat left.pid)" && ok "what a finished command left running is killed" || bad "left running"
kill "$(cat left.pid)" 2>/dev/null
exit $fail
