#!/bin/bash
# picture_stream.sh: a picture of 100000 x 100000 pixels streams out as bands finish, in the memory
# of a few bands (the test sets its own limit with ulimit -v, so a regression fails here instead
# of taking the machine down): with -ps 1, 4 (the default) and 8, and with the ambient cache's
# chunks (-ab 1); interrupted, it leaves a picture to recover; a failed run leaves no file.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
limit=1200000 # KB of address space: a whole band map of this picture would need tens of GB
for opts in "-ps 1" "-ps 4" "-ps 8" "-ab 1 -aa 0.3 -ad 16 -as 0"; do
	rm -f huge.hdr
	(ulimit -v $limit; exec timeout --preserve-status -s INT 8 "$q" -vf cornell.vf -x 100000 -y 100000 $opts -n 2 -w- \
		-o huge.hdr cornell.rad) 2> huge.err
	rc=$?
	rows=$(sed -n 's/^qsrpict: interrupted after \([0-9]*\) of 100000 scanlines; recover with -ro or -r$/\1/p' huge.err)
	size=$(stat -c %s huge.hdr 2> /dev/null || echo 0)
	[ $rc -eq 3 ] && [ "${rows:-0}" -gt 0 ] && [ "$size" -gt $((rows * 1000)) ] &&
		ok "$opts: $rows scanlines written before the interrupt, under ${limit} KB" ||
		bad "$opts: rc $rc, ${rows:-no} rows, $size bytes: $(tail -n 2 huge.err)"
done
rm -f huge.hdr
# A band of a picture 20 million pixels wide does not fit the limit: out of memory, and no file.
(ulimit -v 700000; exec timeout 120 "$q" -vf cornell.vf -x 20000000 -y 20000000 -n 2 -w- -o oom.hdr cornell.rad) 2> oom.err
rc=$?
[ $rc -eq 2 ] && grep -qx 'qsrpict: fatal - out of memory' oom.err && [ ! -e oom.hdr ] &&
	ok "a run that fails leaves no output file" || bad "failed run: rc $rc, file $(ls oom.hdr 2>&1): $(cat oom.err)"
exit $fail
