#!/bin/bash
# ambient_threads.sh: with the ambient cache on, the picture depends neither on the thread count
# nor on timing (docs/ambient.md, "Threads"): -n 1, 2 and 3 and a second -n 2 run give the same
# pixels at -ab 1 and -ab 2 for -ps 1, -ps 4, the quadtree with ambient anchors (also refined by
# -Ed) and srpict's adaptive mode; -Em full is -ps 1 byte for byte, the cache's values included;
# -af files made with -n 1 and -n 3 hold the same records in the same order, and a render that
# starts from such a file gives the same picture for every -n.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
body() { sed '1,/^$/d' "$1"; } # pixels (and the resolution line), or an -af file's records
# 144 pixels across: three chunks a band (64, 64, 16). A guide with lines and a circle.
awk 'BEGIN{w=144;h=144;print "P2"; print w, h; print 255; for(r=0;r<h;r++){l=""; for(x=0;x<w;x++){v=0;
	if (x==int(r*0.9)||x==30||r==100) v=255; dx=x-90;dy=r-45; d=sqrt(dx*dx+dy*dy); if (d>21.5&&d<22.5) v=200; l=l" "v}; print l}}' > guide.pgm
# -ar 8: the records no finer than an eighth of the box, so that the Hessian radii (small in this
# millimetre scene: 74k records at -ab 2 with the default -ar 64) keep the test quick.
V="-vf cornell.vf -x 144 -y 144 -w- -ad 128 -as 32 -ar 8"

# same NAME OPTIONS...: renders with -n 1, 2, 3 and 2 again; all four must have the same pixels.
same() {
	local name=$1; shift
	for n in 1 2 3 2b; do
		"$q" $V "$@" -n "${n%b}" cornell.rad > "$name.$n.hdr" 2> "$name.$n.err" || { bad "$name -n $n failed: $(cat "$name.$n.err")"; return; }
	done
	[ -s "$name.1.hdr" ] || { bad "$name: no picture"; return; }
	for n in 2 3 2b; do
		cmp -s <(body "$name.1.hdr") <(body "$name.$n.hdr") || { bad "$name: -n ${n%b}$([ "$n" = 2b ] && echo ", second run,") differs from -n 1"; return; }
	done
	ok "$name: -n 1, 2, 3 and a second -n 2 give the same pixels"
}
for ab in 1 2; do
	same "ab$ab-ps1" -ab $ab -ps 1
	same "ab$ab-ps4" -ab $ab -ps 4
	same "ab$ab-quadtree" -ab $ab -E guide.pgm -Ea 8
done
same ab1-quadtree-cache -ab 1 -E guide.pgm -Ea 0
same ab1-refined -ab 1 -E guide.pgm -Ed 0.1
same ab1-adaptive -ab 1 -E guide.pgm -Em adaptive
same ab1-aw -ab 1 -ps 1 -aw 10
same ab1-split -ab 1 -ps 1 -aH- # the split-sphere radii (the default is -aH+)
# The test can fail: the pictures are not trivially equal (the cache changes them).
cmp -s <(body ab1-ps1.1.hdr) <(body ab2-ps1.1.hdr) && bad "-ab 1 and -ab 2 give the same picture" || ok "-ab 1 and -ab 2 differ"

# -Em full traces -ps 1's rays in -ps 1's chunks: the same picture with the cache too.
"$q" $V -ab 1 -E guide.pgm -Em full -n 3 cornell.rad > full.hdr
cmp -s <(body full.hdr) <(body ab1-ps1.1.hdr) && ok "-Em full is -ps 1 byte for byte at -ab 1" || bad "-Em full differs from -ps 1 at -ab 1"

# -af: the same records in the same order, whatever the thread count; then from the file.
"$q" $V -ab 2 -ps 1 -n 1 -af one.amb cornell.rad > one.hdr
"$q" $V -ab 2 -ps 1 -n 3 -af three.amb cornell.rad > three.hdr
[ "$(stat -c %s one.amb)" -gt 10000 ] && cmp -s <(body one.amb) <(body three.amb) && ok "-af: -n 1 and -n 3 write the same records in the same order" || bad "-af: the records differ between -n 1 and -n 3"
cmp -s <(body one.hdr) <(body ab2-ps1.1.hdr) && ok "-af does not change the picture" || bad "-af changed the picture"
cp one.amb again1.amb
cp one.amb again2.amb
"$q" $V -ab 2 -ps 4 -n 1 -af again1.amb cornell.rad > again1.hdr
"$q" $V -ab 2 -ps 4 -n 2 -af again2.amb cornell.rad > again2.hdr
cmp -s <(body again1.hdr) <(body again2.hdr) && cmp -s <(body again1.amb) <(body again2.amb) && ok "from an -af file: -n 1 and -n 2 give the same picture and file" || bad "from an -af file: -n 1 and -n 2 differ"
exit $fail
