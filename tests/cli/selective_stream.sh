#!/bin/bash
# selective_stream.sh: the -E modes stream: a picture 2000 x 204800 pixels from a guide as large
# (a 400 MB PGM made here, never stored) is planned and traced band by band, rows written as
# they are done, in the memory of a few bands: quadtree (the default, also with its ambient
# anchors at -ab 1), corners and adaptive, under an address-space limit the test sets itself
# (ulimit -v), where the guide alone, read whole, would take 1.6 GB as floats. Each run is
# interrupted once rows are out; the plan's sample count in the header is the one a small
# picture of the same pattern gives, times the pattern's repeats.
set -u
guide=$(cd "$(dirname "$0")/lib" && pwd)/tall_guide.py # the pattern below, 128 rows
. "$(dirname "$0")/lib/qsrpict_test.sh"
W=2000 P=128 N=1600 H=$((128 * 1600))
limit=1000000 # KB of address space
# The pattern, P rows: a line across, then posts every 128 columns, then nothing.
python3 "$guide" $W $H 0 > big.pgm && python3 "$guide" $W $P 0 > small.pgm || { bad "guides not made"; exit 1; }
# The small picture's count, with its -Ep picture drawn and without (the units against the whole
# plan: selective_tests "[plan_stream]").
small=$("$q" -vf cornell.vf -x $W -y $P -pa 0 -E small.pgm -Ep small_samples.pgm -w- cornell.rad | sed -n 's/^SAMPLED_PIXELS= //p;/^$/q')
streamed=$("$q" -vf cornell.vf -x $W -y $P -pa 0 -E small.pgm -w- cornell.rad | sed -n 's/^SAMPLED_PIXELS= //p;/^$/q')
[ -n "$small" ] && [ "$small" = "$streamed" ] && ok "small pattern: $small samples, with -Ep or without" ||
	bad "small pattern: $small samples with -Ep, $streamed without"

# Runs qsrpict on the big guide under the limit and interrupts it once 2 MB of rows are out (or
# after two minutes): sets rc, rows (scanlines written) and size.
run() {
	rm -f huge.hdr
	(ulimit -v $limit; exec "$q" -vf cornell.vf -x $W -y $H -pa 0 -E big.pgm "$@" -n 2 -w- -o huge.hdr cornell.rad) 2> huge.err &
	local pid=$! i
	for i in $(seq 1200); do
		[ "$(stat -c %s huge.hdr 2> /dev/null || echo 0)" -gt 2000000 ] && break
		kill -0 $pid 2> /dev/null || break
		sleep 0.1
	done
	kill -INT $pid 2> /dev/null
	wait $pid
	rc=$?
	rows=$(sed -n "s/^qsrpict: interrupted after \([0-9]*\) of $H scanlines; recover with -ro or -r\$/\1/p" huge.err)
	size=$(stat -c %s huge.hdr 2> /dev/null || echo 0)
}
for opts in "-Em quadtree" "-Em quadtree -ab 1 -aa 0.3 -ad 16 -as 0" "-Em corners" "-Em adaptive"; do
	run $opts
	if [ $rc -eq 3 ] && [ "${rows:-0}" -gt 0 ] && [ "$size" -gt $((rows * 100)) ]; then
		ok "$opts: $rows of $H scanlines written before the interrupt, under $limit KB"
	else
		bad "$opts: rc $rc, ${rows:-no} rows, $size bytes: $(tail -n 2 huge.err)"
	fi
	case $opts in
	*quadtree*)
		n=$(sed -n 's/^SAMPLED_PIXELS= //p;/^$/q' huge.hdr 2> /dev/null)
		[ "$n" = $((small * N)) ] && ok "$opts: $n samples, the small pattern's $small times $N" ||
			bad "$opts: $n samples, not $small times $N"
		;;
	esac
done
rm -f big.pgm huge.hdr
exit $fail
