#!/bin/bash
# selective_pipeline.sh: the paper's pipeline on the Cornell box at 512x512: snapshot's edge map
# as the guide samples 6-15% of pixels, and the sparse sample picture streams through a pipe into
# nconv, which keeps its header. Parts whose tools are not built say so and are skipped.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 512 -y 512 -w-"

if [ -x "$bin/snapshot" ]; then
	"$bin/snapshot" $V -E edges.pgm cornell.rad 2> snap.err || bad "snapshot failed: $(cat snap.err)"
	"$q" $V -E edges.pgm -Eq tree.pgm cornell.rad > sparse.hdr
	f=$(hval sparse.hdr SAMPLED_FRACTION)
	awk -v f="$f" 'BEGIN { exit !(f >= 0.06 && f <= 0.15) }' && ok "snapshot's edge map: $f of the pixels sampled (6-15%)" || bad "snapshot's edge map samples $f"
else
	echo "skip snapshot is not built: the 6-15% check runs in core_tests on a Sobel of the stock picture"
	printf 'P5\n512 512\n255\n' > edges.pgm; head -c 262144 /dev/zero >> edges.pgm
fi

if [ -x "$bin/nconv" ]; then
	"$q" $V -E edges.pgm cornell.rad | "$bin/nconv" > out.hdr 2> nconv.err; rc=$?
	n=$(sed '/^$/q' out.hdr | grep -c '^qsrpict .*-E edges.pgm')
	res=$(sed -n '/^$/{n;p;q}' out.hdr)
	[ $rc -eq 0 ] && [ "$n" = 1 ] && sed '/^$/q' out.hdr | grep -q '^VIEW= -vtv -vp 278 273 -800' && [ "$res" = "-Y 512 +X 512" ] \
		&& [ "$(hval out.hdr GUIDE)" = edges.pgm ] && ok "qsrpict | nconv: a full picture with qsrpict's header" || bad "pipe into nconv: rc $rc, $(cat nconv.err)"
else
	echo "skip nconv is not built"
fi
exit $fail
