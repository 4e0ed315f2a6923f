#!/bin/bash
# selective_ambient.sh: the selective modes with the ambient cache (-ab 1): anchors (-Ea) against
# the cache at every sample, the same picture run to run, -af files shared between selective and
# full renders both ways, and the -t report of where the time went.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
# mean relative difference of channel means, largest of the three, in percent
meandiff() { "$bin/pcompare" "$1" "$2" | sed -n 's/^mean diff *//p' | tr -d '%+-' | tr ' ' '\n' | sort -g | tail -n 1; }
within() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
awk 'BEGIN{w=96;h=96;print "P2"; print w, h; print 255; for(r=0;r<h;r++){l=""; for(x=0;x<w;x++){v=0;
	if (x==int(r*0.9)||x==20||r==70) v=255; dx=x-60;dy=r-30; d=sqrt(dx*dx+dy*dy); if (d>14.5&&d<15.5) v=200; l=l" "v}; print l}}' > pat.pgm
V="-vf cornell.vf -x 96 -y 96 -w- -ab 1 -ad 128 -as 32"

# Anchors against the cache at every sample: the same samples, values close.
"$q" $V -E pat.pgm -Ea 0 -n 1 cornell.rad > exact.hdr
"$q" $V -E pat.pgm -n 1 -t 100 cornell.rad > anchored.hdr 2> t.txt
[ "$(hval exact.hdr SAMPLING)" = "quadtree -Et 0.1 -En 1 -Ex 8" ] && [ "$(hval anchored.hdr SAMPLING)" = "quadtree -Et 0.1 -En 1 -Ex 8 -Ea 16" ] \
	&& [ "$(hval exact.hdr SAMPLED_PIXELS)" = "$(hval anchored.hdr SAMPLED_PIXELS)" ] && ok "-Ea in the header, same samples" || bad "anchor headers"
d=$(meandiff exact.hdr anchored.hdr)
within "$d" 2 && ok "anchors vs the cache at every sample: channel means within ${d}% (limit 2%)" || bad "anchors differ by $d%"
grep -q 'sparse samples (-Ea 16): [0-9]* anchor values, then [0-9]* from records, [0-9]* interpolated from anchors, [0-9]* computed' t.txt \
	&& grep -Eq '^qsrpict: time [0-9.]+ s: .* ambient [0-9.]+ \([0-9]+%\), direct and the rest of tracing [0-9.]+ \([0-9]+%\)' t.txt \
	&& ok "-t reports the anchors and the ambient share of the time" || bad "-t report: $(cat t.txt)"
# Fewer records with anchors (the point of them).
"$q" $V -E pat.pgm -Ea 0 -n 1 -t 100 cornell.rad 2> t0.txt > /dev/null
r0=$(sed -n 's/^qsrpict: ambient: \([0-9]*\) records.*/\1/p' t0.txt); r8=$(sed -n 's/^qsrpict: ambient: \([0-9]*\) records.*/\1/p' t.txt)
[ -n "$r0" ] && [ -n "$r8" ] && [ "$r8" -lt "$r0" ] && ok "anchors make fewer records ($r8 against $r0)" || bad "records: anchored $r8, exact $r0"

# With one thread the picture is the same run to run; with more, the cache's order noise only.
"$q" $V -E pat.pgm -n 1 cornell.rad > again.hdr
[ -s again.hdr ] && cmp -s <(body anchored.hdr) <(body again.hdr) && ok "-ab 1, -n 1: same picture run to run" || bad "-ab 1 -n 1 differs run to run"
"$q" $V -E pat.pgm -n 3 cornell.rad > n3.hdr
d=$(meandiff anchored.hdr n3.hdr)
within "$d" 2 && ok "-ab 1, -n 3: within ${d}% of -n 1 (limit 2%)" || bad "-n 3 differs by $d%"

# -af made by a selective run, read by a full run, and the other way round.
"$q" $V -ps 1 -n 1 cornell.rad > full.hdr
"$q" $V -E pat.pgm -af sel.amb cornell.rad > sel.hdr
"$q" $V -ps 1 -af sel.amb -t 100 cornell.rad > full_from_sel.hdr 2> t1.txt; rc=$?
loaded=$(sed -n 's/.*made here, \([0-9]*\) from file.*/\1/p' t1.txt)
d=$(meandiff full.hdr full_from_sel.hdr)
[ $rc -eq 0 ] && [ "${loaded:-0}" -gt 0 ] && within "$d" 2 && ok "full run reads a selective run's -af ($loaded records, within ${d}%)" || bad "full from selective -af: rc $rc, loaded '$loaded', diff $d%"
"$q" $V -ps 1 -af full.amb cornell.rad > /dev/null
"$q" $V -E pat.pgm -af full.amb -t 100 cornell.rad > sel_from_full.hdr 2> t2.txt; rc=$?
made=$(sed -n 's/.*records (\([0-9]*\) made here.*/\1/p' t2.txt)
d=$(meandiff sel.hdr sel_from_full.hdr)
[ $rc -eq 0 ] && [ -n "$made" ] && [ "$made" -lt "$r8" ] && within "$d" 2 && ok "selective run reads a full run's -af (makes $made records, within ${d}%)" || bad "selective from full -af: rc $rc, made '$made', diff $d%"
# Anchors are for the cache: -aa 0 (no cache) and -ab 0 leave the picture as without them.
"$q" -vf cornell.vf -x 96 -y 96 -w- -E pat.pgm cornell.rad > ab0.hdr
"$q" -vf cornell.vf -x 96 -y 96 -w- -E pat.pgm -Ea 0 cornell.rad > ab0_exact.hdr
cmp -s <(body ab0.hdr) <(body ab0_exact.hdr) && [ "$(hval ab0.hdr SAMPLING)" = "quadtree -Et 0.1 -En 1 -Ex 8" ] && ok "-ab 0: no anchors" || bad "-ab 0 anchors changed the picture"
exit $fail
