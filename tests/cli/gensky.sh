#!/bin/bash
# gensky.sh: qsr's gensky against stock gensky's output for many dates and options, a room lit by
# `!gensky` (run in the scene reader's process) against stock rpict's pictures of the room lit by
# stock gensky, warnings, and one-line errors.
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
g="$bin/gensky"
ref="$data/reference/gensky"
export PATH="$bin:$PATH"
unset RAYPATH

# Every case: the same lines as stock's, number for number (the outputs are byte-identical).
n=0
while read -r line; do
	n=$((n + 1))
	want="$ref/$(printf %02d $n).sky"
	# shellcheck disable=SC2086 # the case's words
	if "$g" $line > sky.txt 2> err.txt && cmp -s sky.txt "$want"; then ok "gensky $line"
	else bad "gensky $line: $(diff sky.txt "$want" | head -5 | tr '\n' ' ') $(cat err.txt)"; fi
done < "$ref/cases.txt"
if "$g" -defaults | cmp -s - "$ref/defaults.txt"; then ok "gensky -defaults"
else bad "gensky -defaults differs from stock's"; fi

# The sun too close to the zenith: one warning line, and the comment in the output.
"$g" 6 21 +12 -a 23.4 -o 120 > sky.txt 2> err.txt
w="gensky: warning - sun too close to zenith, reducing altitude to 87 degrees"
if [ "$(cat err.txt)" = "$w" ] && grep -q '^# warning - sun too close' sky.txt; then ok "zenith warning"
else bad "zenith warning: $(cat err.txt)"; fi
"$g" 3 21 12 -o 10 > sky.txt 2> err.txt
if [ "$(cat err.txt)" = "gensky: warning - -7.3 hours between standard meridian and longitude" ]
then ok "meridian warning"; else bad "meridian warning: $(cat err.txt)"; fi

# A room with a window, lit by qsr's gensky through !gensky, against stock rpict's pictures of the
# same room lit by stock gensky's output.
cp "$ref/room.rad" "$ref/room.vf" .
{ echo '!gensky 3 21 14 -a 40 -o 105 -m 105'; cat room.rad; } > ours.rad
{ cat "$ref/room_sky.rad" room.rad; } > stock.rad
for c in "ab0_pj0|-ab 0|0.02|0.10" "ab1|-ab 1 -aa 0 -ad 1024 -as 0|0.02|0.10"; do
	IFS='|' read -r name opts m r <<< "$c"
	# shellcheck disable=SC2086 # the options' words
	if "$q" -vf room.vf -x 64 -y 48 -pj 0 -ps 1 $opts ours.rad > room.hdr 2> err.txt; then
		if out=$("$bin/pcompare" -m "$m" -r "$r" "$ref/room_$name.hdr" room.hdr); then
			ok "room lit by !gensky as stock rpict with stock gensky ($opts): $(echo "$out" | sed -n 3p)"
		else bad "room $name differs from stock: $(echo "$out" | tr '\n' ' ')"; fi
	else bad "qsrpict room $opts: $(cat err.txt)"; fi
done
# The same room lit by stock gensky's output and by ours: the same picture.
"$q" -vf room.vf -x 64 -y 48 -pj 0 -ps 1 -ab 0 stock.rad > stock_sky.hdr 2> err.txt
"$q" -vf room.vf -x 64 -y 48 -pj 0 -ps 1 -ab 0 ours.rad > ours_sky.hdr 2>> err.txt
if cmp -s <(body stock_sky.hdr) <(body ours_sky.hdr); then ok "our sky renders as stock gensky's"
else bad "room with our sky differs from stock gensky's: $(cat err.txt)"; fi

# Bad command lines: one line naming the problem, exit 1, nothing on stdout.
u="usage: gensky month day hour [options] | gensky -ang altitude azimuth [options] | gensky -defaults"
expect 1 "gensky: fatal - arg count; $u" "$g" 3 21
expect 1 "gensky: fatal - bad month \"13\"; $u" "$g" 13 1 12
expect 1 "gensky: fatal - bad day \"0\"; $u" "$g" 3 0 12
expect 1 "gensky: fatal - unknown option \"-x\"; $u" "$g" 3 21 12 -x
expect 1 "gensky: fatal - bad option \"foo\"; $u" "$g" 3 21 12 foo
expect 1 "gensky: fatal - missing value for option -a" "$g" 3 21 12 -a
expect 1 "gensky: fatal - bad number \"north\" for option -a" "$g" 3 21 12 -a north
expect 1 "gensky: fatal - bad time \"noon\"" "$g" 3 21 noon
expect 1 "gensky: fatal - bad time format \"+12EST\"" "$g" 3 21 +12EST
z="YST YDT PST PDT MST MDT CST CDT EST EDT AST ADT NST NDT GMT BST CET CEST EET EEST AST ADT GST GDT IST IDT JST NDT NZST NZDT"
expect 1 "gensky: fatal - unknown time zone \"PQT\" (known: $z)" "$g" 3 21 12PQT
expect 1 "gensky: fatal - bad angle after -ang; $u" "$g" -ang high 20 -c
exit $fail
