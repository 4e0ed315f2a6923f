#!/bin/bash
# xform_stream.sh: xform writes as it goes: an array of a hundred million copies piped into head
# ends at once, in bounded memory, by SIGPIPE (or a write error where SIGPIPE is ignored).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
x="$bin/xform"
n=$( (ulimit -v 300000; timeout 30 "$x" -a 100000000 -t 1 0 0 cornell.rad | head -c 100 | wc -c; exit "${PIPESTATUS[0]}") ); rc=$?
[ "$n" = 100 ] && [ $rc -eq 141 ] && ok "an endless array streams: head gets its 100 bytes and xform ends by SIGPIPE" ||
	bad "xform -a 100000000 | head: $n bytes, status $rc (124: it ran on; 134/139: out of memory)"
(trap '' PIPE; ulimit -v 300000; timeout 30 "$x" -a 100000000 -t 1 0 0 cornell.rad 2> pipe.err | head -c 10 > /dev/null; exit "${PIPESTATUS[0]}"); rc=$?
[ $rc -eq 2 ] && grep -qx 'xform: fatal - error writing standard output: Broken pipe' pipe.err &&
	ok "SIGPIPE ignored: a system error (exit 2) at the first failed write" || bad "SIGPIPE ignored: status $rc: $(cat pipe.err)"
# What streams is what a whole run writes: the first element's records, byte for byte.
"$x" -a 3 -t 1 0 0 cornell.rad > three.rad || bad "xform -a 3 failed"
"$x" -a 100000000 -t 1 0 0 cornell.rad | head -c "$(stat -c %s three.rad)" | head -n 20 > first.txt
head -n 20 three.rad | cmp -s - first.txt && ok "the stream starts with what a finished run holds" || bad "the stream differs"
exit $fail
