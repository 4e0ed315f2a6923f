#!/bin/bash
# scene_warnings.sh: a render that can only be black says so, as stock does: an empty scene file,
# no light source and no glow ("no light sources found"), a scene no view ray meets; -w- quiets them.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 16 -y 16"
warns() { grep -c "^qsrpict: warning - $1\$" "$2"; }
miss='no ray from the view met the scene: the picture is black (is the view outside the scene, or the scene scaled to nothing?)'
: > empty.rad
"$q" $V empty.rad > e.hdr 2> e.err; rc=$?
[ $rc -eq 0 ] && [ "$(warns 'empty.rad: empty file' e.err)" = 1 ] && [ "$(warns 'no light sources found' e.err)" = 1 ] &&
	[ "$(warns "$miss" e.err)" = 1 ] && ok "an empty scene: empty file, no light sources, no ray met it" || bad "empty: rc $rc: $(cat e.err)"
sed 's/^void light lamp$/void plastic lamp/; s/^3 40 32 22$/5 .5 .5 .5 0 0/' cornell.rad > dark.rad # the lamp a grey panel
"$q" $V dark.rad > d.hdr 2> d.err
[ "$(warns 'no light sources found' d.err)" = 1 ] && [ "$(warns "$miss" d.err)" = 0 ] &&
	ok "no emitter: no light sources found (and the view meets the scene)" || bad "dark: $(cat d.err)"
# A glow without a proximity radius lights the scene through the ambient calculation only.
printf 'void glow sky 0 0 4 1 1 1 0\nsky source s 0 0 4 0 0 1 180\n' > sky.rad
"$q" $V -ab 1 -w+ dark.rad sky.rad > s.hdr 2> s1.err
"$q" $V -ab 0 dark.rad sky.rad > s.hdr 2> s0.err
[ "$(warns 'no light sources found' s1.err)" = 0 ] && [ "$(warns 'no light sources found' s0.err)" = 1 ] &&
	ok "a glow counts as light with -ab 1, not with -ab 0 (as stock)" || bad "glow: $(cat s1.err) / $(cat s0.err)"
# The Cornell box scaled to nothing: every ray misses it; and a proper render warns of neither.
echo '!xform -s 1e-9 cornell.rad' > tiny.rad
"$q" $V -w+ tiny.rad > t.hdr 2> t.err
[ "$(warns "$miss" t.err)" = 1 ] && [ "$(warns 'no light sources found' t.err)" = 0 ] && ok "a scene scaled to nothing: every ray missed" ||
	bad "tiny: $(cat t.err)"
"$q" $V cornell.rad > c.hdr 2> c.err
! grep -q 'no light\|met the scene\|empty file' c.err && ok "the Cornell box: none of these" || bad "cornell: $(cat c.err)"
"$q" $V -w- empty.rad > w.hdr 2> w.err
[ ! -s w.err ] && ok "-w- quiets them" || bad "-w-: $(cat w.err)"
exit $fail
