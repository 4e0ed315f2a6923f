#!/bin/bash
# scene_hostile_text.sh: hostile bytes in a scene: messages show control characters and stray
# bytes escaped (a carriage return cannot hide the message, an escape sequence cannot clear the
# screen); numbers only in Radiance's form ("0x10" is refused, as stock oconv does).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
V="-vf cornell.vf -x 8 -y 8"
printf 'void plas\001\033[2Jtic m 0 0 5 .5 .5 .5 0 0\n' > ctl.rad
out=$("$q" $V ctl.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - ctl.rad:1: unknown type "plas\x01\x1b[2Jtic"' ] &&
	ok "control characters in a type are escaped" || bad "rc $rc: $(printf %s "$out" | od -c | head -3)"
printf '!exit 3\r\n' > dos.rad
out=$("$q" $V dos.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - dos.rad:1: command failed (exit status 3): exit 3\r' ] &&
	ok "a DOS line end in a command shows as \\r" || bad "rc $rc: $(printf %s "$out" | od -c | head -3)"
printf 'void plastic "caf\303\251 \377" 0 0 5 .5 .5 .5 0 0\nx sphere s 0 0 4 0 0 0 1\n' > bytes.rad
out=$("$q" $V bytes.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - bytes.rad:2: sphere "s": undefined modifier "x"' ] && ok "a quoted UTF-8 name reads" ||
	bad "rc $rc: $out"
printf 'void plastic "caf\303\251 \377" 0 0 5 9 .5 .5 0 0\n' > warn.rad
"$q" $V -w+ warn.rad > /dev/null 2> warn.err
grep -q '^qsrpict: warning - warn.rad:1: plastic "café \\xff": colour 9 is above 1' warn.err &&
	ok "warnings too: UTF-8 kept, a stray byte escaped" || bad "warning: $(od -c warn.err | head -3)"
printf 'void plastic m 0 0 5 0x10 .5 .5 0 0\n' > hex.rad
out=$("$q" $V hex.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$out" = 'qsrpict: fatal - hex.rad:1: bad real argument "0x10" for plastic "m"' ] &&
	ok "0x10 is not a number in a scene" || bad "rc $rc: $out"
for w in inf nan 1e .5e+ 0x1p3; do
	printf 'void plastic m 0 0 5 .5 .5 %s 0 0\n' "$w" > num.rad
	out=$("$q" $V num.rad 2>&1 >/dev/null); rc=$?
	[ $rc -eq 1 ] && [ "$out" = "qsrpict: fatal - num.rad:1: bad real argument \"$w\" for plastic \"m\"" ] || bad "$w: rc $rc: $out"
done
printf 'void plastic m 0 0 5 +.5 5e-1 1. 0 0\nm sphere s 0 0 4 0 0 0 1\n' > good.rad
"$q" $V -w- good.rad > /dev/null && ok "+.5 5e-1 1. are numbers" || bad "Radiance's number forms refused"
# xform's messages as well.
out=$("$bin/xform" -t 1 0 0 ctl.rad 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -qF 'plas\x01\x1b[2Jtic' && ! echo "$out" | grep -q $'\033' &&
	ok "xform escapes them too" || bad "xform: rc $rc: $(printf %s "$out" | od -c | head -3)"
exit $fail
