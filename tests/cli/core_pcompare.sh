#!/bin/bash
# core_pcompare.sh: pcompare's reduction of a larger test picture to the reference's size (-a a
# box, -g pfilt's Gaussian) and its comparison in radiance (-u: EXPOSURE undone), on flat
# pictures written here byte by byte.
set -u
bin=${QSR_BIN:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
# pic W H EXPOSURE BYTES...: a flat RGBE picture, each pixel's four bytes given in octal
pic() {
	local w=$1 h=$2 e=$3; shift 3
	printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=%s\n\n-Y %d +X %d\n' "$e" "$h" "$w"
	for p in "$@"; do printf "$p"; done
}
one='\200\200\200\201'   # 1.0 (128.5/256 * 2)
half='\200\200\200\200'  # 0.5
pic 1 1 1 "$one" > ref.hdr
pic 2 2 1 "$one" "$one" "$one" "$one" > flat.hdr
pic 2 2 1 "$one" "$half" "$one" "$half" > mixed.hdr
pic 2 2 2 "$one" "$one" "$one" "$one" > exposed.hdr
pic 3 3 1 "$one" "$one" "$one" "$one" "$one" "$one" "$one" "$one" "$one" > odd.hdr
mean() { "$bin/pcompare" "$@" | sed -n 's/^test mean  //p'; }
[ "$(mean -a ref.hdr flat.hdr)" = "1.004 1.004 1.004" ] && ok "-a: a flat 2x2 averages to its value" || bad "-a flat: $(mean -a ref.hdr flat.hdr)"
[ "$(mean -a ref.hdr mixed.hdr)" = "0.7529 0.7529 0.7529" ] && ok "-a: the box mean of 1 and 0.5" || bad "-a mixed: $(mean -a ref.hdr mixed.hdr)"
[ "$(mean -g 1 ref.hdr flat.hdr)" = "1.004 1.004 1.004" ] && ok "-g: a flat picture stays flat" || bad "-g flat: $(mean -g 1 ref.hdr flat.hdr)"
[ "$(mean -a -u ref.hdr exposed.hdr)" = "0.502 0.502 0.502" ] && ok "-u: the test's EXPOSURE=2 undone" || bad "-u: $(mean -a -u ref.hdr exposed.hdr)"
"$bin/pcompare" -a -m 0.01 ref.hdr flat.hdr > /dev/null && ok "-a: within the limits" || bad "-a: limits"
"$bin/pcompare" -a -u -m 0.01 ref.hdr exposed.hdr > /dev/null; [ $? = 1 ] && ok "-u: half the radiance fails -m 0.01" || bad "-u: limits"
"$bin/pcompare" -f 0.1 flat.hdr mixed.hdr > /dev/null; [ $? = 1 ] && ok "-f: a full-resolution rRMS of 0.33 fails -f 0.1" || bad "-f: limits"
"$bin/pcompare" -f 0.5 flat.hdr mixed.hdr > /dev/null && ok "-f: and passes -f 0.5" || bad "-f 0.5"
err=$("$bin/pcompare" -a flat.hdr odd.hdr 2>&1 > /dev/null)
[ "$err" = "pcompare: fatal - -a: the test picture (3x3) is not a whole multiple of the reference (2x2)" ] && ok "$err" || bad "odd size: '$err'"
exit $fail
