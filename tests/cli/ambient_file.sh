#!/bin/bash
# ambient_file.sh: -af ambient files with real qsrpict processes (docs/ambient.md): a second run reuses the
# file (no ambient rays, the same picture), a file written with other options or by another
# program is refused with a message, two processes rendering at once into one file lose nothing,
# an interrupted render keeps its records, and -aa 0 leaves the file alone with stock's warning.
set -u
. "$(dirname "$0")/lib/reference_test.sh"
bad() { echo "FAIL $*"; fail=1; }
q() { "$bin/qsrpict" -vf indirect.vf -ps 1 "$@" expanded/indirect.rad; }
# "N made here, M from file, K shared" from a -t report
made() { sed -n 's/.*(\([0-9]*\) made here.*/\1/p' "$1"; }
loaded() { sed -n 's/.* made here, \([0-9]*\) from file.*/\1/p' "$1"; }

# 1. A new file, then a second run of the same command: every value comes from the file.
q -x 64 -y 64 -ab 1 -af "$tmp/a.amb" -t 100 > "$tmp/1.hdr" 2> "$tmp/1.err" || bad "first -af run failed: $(cat "$tmp/1.err")"
n1=$(made "$tmp/1.err")
[ "${n1:-0}" -gt 100 ] || bad "first run made ${n1:-no} records"
head -1 "$tmp/a.amb" | grep -q '^#?RADIANCE$' || bad "ambient file has no Radiance header"
grep -aq '^FORMAT=Radiance_ambval$' "$tmp/a.amb" || bad "ambient file has no FORMAT=Radiance_ambval"
grep -aq '^QSR_AMBIENT= -av 0 0 0 -aw 0 -ab 1 -aa 0.2 -ad 512 -as 128 -ar 64 ' "$tmp/a.amb" || bad "ambient options not in the header"
q -x 64 -y 64 -ab 1 -af "$tmp/a.amb" -t 100 > "$tmp/2.hdr" 2> "$tmp/2.err" || bad "second -af run failed"
[ "$(made "$tmp/2.err")" = 0 ] || bad "second run made $(made "$tmp/2.err") records (want 0)"
[ "$(loaded "$tmp/2.err")" = "$n1" ] || bad "second run loaded $(loaded "$tmp/2.err") records, the first made $n1"
grep -q ' 0 ambient rays' "$tmp/2.err" || bad "second run traced ambient rays: $(grep ambient: "$tmp/2.err")"
out=$("$bin/pcompare" -m 0.01 -c 0.05 "$tmp/1.hdr" "$tmp/2.hdr") || bad "reused cache gives another picture: $out"

# 2. Other options, another program's file, a picture: refused (exit 1), the file untouched.
size=$(stat -c %s "$tmp/a.amb")
q -x 16 -y 16 -ab 2 -ad 256 -af "$tmp/a.amb" > /dev/null 2> "$tmp/3.err"; rc=$?
[ $rc = 1 ] || bad "file with other options: exit $rc, want 1"
grep -q "qsrpict: fatal - ambient file \"$tmp/a.amb\" was written with other ambient options: this run has -ab 2 (file: -ab 1), -ad 256 (file: -ad 512); give the same options or another file" "$tmp/3.err" ||
	bad "file with other options: message was: $(cat "$tmp/3.err")"
[ "$(stat -c %s "$tmp/a.amb")" = "$size" ] || bad "a refused file was changed"
printf '#?RADIANCE\nrtrace -av 0 0 0 -aw 0 -ab 1 -aa .2 -ad 512 -as 128 -ar 64 room.oct\nFORMAT=Radiance_ambval\n\n\002\061' > "$tmp/stock.amb"
q -x 16 -y 16 -ab 1 -af "$tmp/stock.amb" > /dev/null 2> "$tmp/4.err"; rc=$?
[ $rc = 1 ] && grep -q 'was written by another program (rtrace -av 0 0 0' "$tmp/4.err" || bad "stock ambient file: exit $rc: $(cat "$tmp/4.err")"
cp indirect_ab1.hdr "$tmp/pic.amb"
q -x 16 -y 16 -ab 1 -af "$tmp/pic.amb" > /dev/null 2> "$tmp/5.err"; rc=$?
[ $rc = 1 ] && grep -q 'is not a Radiance ambient file (FORMAT=32-bit_rle_rgbe)' "$tmp/5.err" || bad "picture as ambient file: exit $rc: $(cat "$tmp/5.err")"

# 3. Two processes at once into one new file, sharing as they go: nothing lost, nothing torn.
for i in 1 2; do
	q -x 96 -y 96 -ab 2 -ad 256 -af "$tmp/s.amb" -t 100 -n 1 > "$tmp/s$i.hdr" 2> "$tmp/s$i.err" &
done
wait
m1=$(made "$tmp/s1.err"); m2=$(made "$tmp/s2.err")
q -x 1 -y 1 -ab 2 -ad 256 -af "$tmp/s.amb" -t 100 > /dev/null 2> "$tmp/s3.err" || bad "reading the shared file failed: $(cat "$tmp/s3.err")"
[ "$(loaded "$tmp/s3.err")" = $((m1 + m2)) ] || bad "shared file holds $(loaded "$tmp/s3.err") records, the processes made $m1 + $m2"
grep -q 'corrupted' "$tmp/s3.err" && bad "shared file has corrupted records"
# (Two identical renders in lockstep make the same records before the other's arrive; what
# matters is that each received the other's.)
for i in 1 2; do
	grep -q ', [1-9][0-9]* shared by other processes' "$tmp/s$i.err" || bad "process $i received no records: $(grep ambient: "$tmp/s$i.err")"
done
for i in 1 2; do
	out=$("$bin/pcompare" -m 0.03 "$tmp/s1.hdr" "$tmp/s$i.hdr") || bad "shared render $i: $out"
done

# 4. An interrupted render still writes the records it made (qsrpict exits 3 on SIGINT).
q -x 256 -y 256 -ab 2 -af "$tmp/i.amb" -t 100 -n 1 > "$tmp/i.hdr" 2> "$tmp/i.err" &
pid=$!
sleep 2
kill -INT $pid 2> /dev/null
wait $pid; rc=$?
if [ $rc = 3 ]; then
	q -x 1 -y 1 -ab 2 -af "$tmp/i.amb" -t 100 > /dev/null 2> "$tmp/i2.err"
	[ "$(loaded "$tmp/i2.err")" -gt 0 ] 2> /dev/null || bad "interrupted render left no records: $(cat "$tmp/i2.err")"
elif [ $rc != 0 ]; then
	bad "interrupted render: exit $rc"
fi

# 5. -aa 0 does not use a cache: stock's warning, no file.
q -x 16 -y 16 -ab 1 -aa 0 -ad 16 -af "$tmp/z.amb" > /dev/null 2> "$tmp/z.err"
grep -q "qsrpict: warning - zero ambient accuracy so \"$tmp/z.amb\" not opened" "$tmp/z.err" || bad "-aa 0 -af: $(cat "$tmp/z.err")"
[ -e "$tmp/z.amb" ] && bad "-aa 0 created the ambient file"

[ $fail = 0 ] && echo "ok   ambient files: reuse, refusal, two processes ($m1 + $m2 records), interrupt, -aa 0"
exit $fail
