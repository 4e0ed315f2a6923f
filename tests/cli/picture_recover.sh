#!/bin/bash
# picture_recover.sh: -r and -ro take the view and the resolution from the picture they recover,
# as rpict does (a view on the command line must be the same one); the rows done are copied as
# they are read; a sparse sample picture is recovered only as one (with -E).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 48 -y 48 -w-"
"$q" $V -o full.hdr cornell.rad || bad "the reference render failed"
size=$(stat -c %s full.hdr)
head -c $((size / 2)) full.hdr > part.hdr
cp part.hdr part2.hdr
# No view and no size: both from the picture.
"$q" -w- -r part.hdr -o rec.hdr cornell.rad 2> rec.err; rc=$?
[ $rc -eq 0 ] && cmp -s <(body full.hdr) <(body rec.hdr) && [ "$(hval rec.hdr VIEW)" = "$(hval full.hdr VIEW)" ] &&
	ok "-r with no view options: the picture's view and size, the same pixels" || bad "-r: rc $rc: $(cat rec.err)"
# The same view given again is fine; another size on the command line yields to the picture's.
"$q" $V -r part.hdr -o rec2.hdr cornell.rad 2> rec2.err && cmp -s <(body full.hdr) <(body rec2.hdr) &&
	ok "-r with the picture's own view" || bad "-r same view: $(cat rec2.err)"
"$q" -vf cornell.vf -x 20 -y 20 -w- -r part.hdr -o rec3.hdr cornell.rad 2> rec3.err && cmp -s <(body full.hdr) <(body rec3.hdr) &&
	ok "-r: the picture's resolution, not -x/-y (as rpict)" || bad "-r other size: $(cat rec3.err)"
# A conflicting view is refused before any output is made.
out=$("$q" -vf cornell.vf -vp 1 2 3 -w- -r part.hdr -o rec4.hdr cornell.rad 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q '^qsrpict: fatal - -r part.hdr: the picture was rendered with another view (VIEW= -vtv -vp ' &&
	[ ! -e rec4.hdr ] && ok "a different view on the command line is refused" || bad "conflict: rc $rc: $out"
# -ro: in place.
"$q" -w- -ro part2.hdr cornell.rad 2> ro.err && cmp -s <(body full.hdr) <(body part2.hdr) &&
	ok "-ro in place: the same pixels" || bad "-ro: $(cat ro.err)"
# A sparse sample picture: only with the guide that made it.
pgm 48 48 0 > guide.pgm
"$q" $V -E guide.pgm -o sparse.hdr cornell.rad || bad "the sparse render failed"
ssize=$(stat -c %s sparse.hdr)
head -c $((ssize * 2 / 3)) sparse.hdr > sparse_part.hdr
out=$("$q" -w- -r sparse_part.hdr -o srec.hdr cornell.rad 2>&1); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - -r sparse_part.hdr: a sparse sample picture (SAMPLED_PIXELS=): recover it with the -E options that made it' ] &&
	[ ! -e srec.hdr ] && ok "a sparse picture recovered without -E is refused" || bad "sparse without -E: rc $rc: $out"
"$q" -w- -E guide.pgm -r sparse_part.hdr -o srec2.hdr cornell.rad 2> srec2.err && cmp -s <(body sparse.hdr) <(body srec2.hdr) &&
	[ "$(hval srec2.hdr SAMPLED_PIXELS)" = "$(hval sparse.hdr SAMPLED_PIXELS)" ] &&
	ok "with its guide, the sparse picture recovers to the same samples" || bad "sparse with -E: $(cat srec2.err)"
exit $fail
