#!/bin/bash
# suite.sh: Radiance's own regression scenes (../shared/radiance-tests) rendered by qsrpict with the
# exact oconv and rpict command lines in their references' headers, at the suite's own 2048 pixels
# (SIZE to change it), reduced as the suite reduces them and judged by the suite's own criterion.
#
#   bash bench/suite.sh [qsr-bin]            SCENES="patterns wgmdf inst mesh" SIZE=2048
#   STOCK_RADIANCE=/path/to/radiance/bin ... also renders each with stock rpict (timed beside ours)
#
# The suite (its Makefile): rpict at 2048x2048, then `pfilt -1 -e EXP -r .6 -x /2 -y /2`,
# `pfilt -1 -r 1 -x 128 -y 128 -pa 1`, then `radcompare -rel 0.007 -rms 0.1 -max 1.5` against
# ref/NAME_def.hdr. With STOCK_RADIANCE the reduction and the verdict are stock's own pfilt and
# radcompare; without it, pcompare's Gaussian reduction (-g 1 -u) with the suite's rRMS limit and
# a 2% mean limit stand in (a stand-in: say so in any figure quoted from it). Left out of the
# references' options: -af (no ambient file is kept) and -ms (qsrpict has no media).
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$top/build/bin}" && pwd)
suite=${SUITE:-$top/../shared/radiance-tests}
size=${SIZE:-2048}
scenes=${SCENES:-patterns wgmdf inst mesh}
[ -f "$suite/patterns.rif" ] || { echo "suite.sh: skipped - Radiance's regression suite not found in $suite"; exit 0; }
[ -x "$bin/qsrpict" ] || { echo "suite.sh: fatal - no $bin/qsrpict (build first)" >&2; exit 1; }
stock=
if [ -n "${STOCK_RADIANCE:-}" ]; then
	stock=$(cd "$STOCK_RADIANCE" && pwd)
	for t in rpict oconv pfilt radcompare; do
		[ -x "$stock/$t" ] || { echo "suite.sh: fatal - $stock/$t not found" >&2; exit 1; }
	done
else
	echo "suite.sh: STOCK_RADIANCE unset: stock is not timed, and pcompare stands in for pfilt and radcompare"
fi
export RAYPATH=.:$(cd "$suite/../radiance-lib" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$suite" || exit 1

# header_line REF N: the Nth line of a picture's header (its command lines are lines 2 and 3).
header_line() { sed -n "$2p" "$1"; }
# rpict_opts LINE: the reference's rpict options, less -af/-ms, at $size pixels.
rpict_opts() {
	echo "$1" | sed -e 's/^rpict //' -e 's/ -af [^ ]*//' -e 's/ -ms [^ ]*//' \
		-e "s/-x 2048 -y 2048/-x $size -y $size/"
}
# timed OUT command...: runs it, prints "wall cpu" (seconds)
timed() {
	local out=$1; shift
	/usr/bin/time -f "%e %U %S" -o "$tmp/time" "$@" > "$out" 2> "$tmp/err" || {
		echo "suite.sh: command failed: $* ($(tail -n 1 "$tmp/err"))" >&2; return 1; }
	awk '{printf "%s %.2f\n", $1, $2 + $3}' "$tmp/time"
}
# verdict PICTURE REF EXPOSURE: the suite's reduction and comparison
verdict() {
	if [ -n "$stock" ]; then
		"$stock/pfilt" -1 -e "$3" -r .6 -x /2 -y /2 "$1" | "$stock/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 > "$1.small"
		if "$stock/radcompare" -rel 0.007 -rms 0.1 -max 1.5 "$2" "$1.small" > "$tmp/cmp" 2>&1; then
			echo pass
		else echo "fail($(grep -v warning "$tmp/cmp" | head -n 1 | sed 's/^radcompare: //' | cut -c1-70))"; fi
	else
		if "$bin/pcompare" -m 0.02 -f 0.10 -g 1 -u "$2" "$1" > "$tmp/cmp" 2>&1; then echo "pass(pcompare)"
		else echo "fail(pcompare: $(sed -n 3,4p "$tmp/cmp" | tr '\n' ' '))"; fi
	fi
}

printf '%-9s %5s %10s %10s %10s %10s %6s  %-24s %s\n' scene size qsr_wall qsr_cpu stock_wall stock_cpu wall \
	"qsrpict verdict" "stock verdict"
for name in $scenes; do
	ref=ref/${name}_def.hdr
	[ -f "$ref" ] || { echo "$name: no $ref" >&2; continue; }
	oconv_line=$(header_line "$ref" 2)
	rpict_line=$(header_line "$ref" 3)
	exposure=$(sed -n 's/^pfilt -1 -e \([^ ]*\) .*/\1/p' "$ref" | head -n 1)
	# The oconv line's arguments, quoted commands (!xform ...) kept whole (the suite's own data).
	eval "files=(${oconv_line#oconv })"
	read -r -a opts <<< "$(rpict_opts "$rpict_line")"
	q=$(timed "$tmp/$name.qsr.hdr" "$bin/qsrpict" -w "${opts[@]}" "${files[@]}") || { echo "$name: qsrpict failed"; continue; }
	qv=$(verdict "$tmp/$name.qsr.hdr" "$ref" "${exposure:-1}")
	s="- -" sv=-
	if [ -n "$stock" ]; then
		PATH="$stock:$PATH" "$stock/oconv" "${files[@]}" > "$tmp/$name.oct" 2> "$tmp/err" ||
			{ echo "$name: stock oconv failed: $(tail -n 1 "$tmp/err")"; continue; }
		s=$(PATH="$stock:$PATH" timed "$tmp/$name.stock.hdr" "$stock/rpict" -w "${opts[@]}" "$tmp/$name.oct") || s="- -"
		[ "$s" != "- -" ] && sv=$(verdict "$tmp/$name.stock.hdr" "$ref" "${exposure:-1}")
	fi
	read -r qw qc <<< "$q"
	read -r sw sc <<< "$s"
	ratio=$(awk -v a="$qw" -v b="$sw" 'BEGIN { if (b + 0 > 0) printf "%.2f", a / b; else printf "-" }')
	printf '%-9s %5s %10s %10s %10s %10s %6s  %-24s %s\n' "$name" "$size" "$qw" "$qc" "$sw" "$sc" "$ratio" "$qv" "$sv"
done
