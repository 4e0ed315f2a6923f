#!/bin/bash
# core_reference.sh: every -ab 0 picture of tests/data/reference, rendered with its recorded command
# (rpict replaced by qsrpict, the octree by the .rad file), against stock rpict's picture.
# Jittered pictures: channel means within 2% and clamped rRMS of 4x4 block means within 3x the
# stock-against-stock noise floor (README "Tolerances of about 3x"). -pj 0 pictures (per-pixel
# comparable): means within 2% and rRMS of 4x4 block means (unclamped) within 5%.
set -u
. "$(dirname "$0")/lib/reference_test.sh"
while IFS=$'\t' read -r file cmd wall rays mr mg mb draws dmrms dmmax nrrms nrrms4 nrrms4c; do
	case "$file" in file|*_ab1*|*_ab2*) continue ;; esac
	name=${file%.hdr}
	scene=$(echo "$cmd" | sed -e 's/^rpict //' -e 's/ > .*//' -e 's/\([a-z_]*\)\.oct/\1.rad/')
	"$bin/qsrpict" $scene > "$tmp/$file" 2> "$tmp/$name.err" || { echo "FAIL $file: qsrpict failed"; cat "$tmp/$name.err"; fail=1; continue; }
	if [[ $name == *_pj0 ]]; then
		lim="-m 0.02 -r 0.05"
	else
		c=$(awk -v n="$nrrms4c" 'BEGIN { if (n == "n/a") n = 0; l = 3 * n; if (l < 0.05) l = 0.05; print l }')
		lim="-m 0.02 -c $c"
	fi
	if out=$("$bin/pcompare" $lim "$file" "$tmp/$file"); then
		echo "ok   $file: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		echo "FAIL $file ($lim): $(echo "$out" | tr '\n' ' ')"; fail=1
	fi
done < stats.tsv
# The Cornell box at 512x512 (reference/cornell/README.md), both jitter settings.
cd cornell
# No stock noise floor is given for the jittered one: its visible lamp edges move with the jitter
# (0.07 measured), so it gets 0.1; its -pj 0 twin is the per-pixel check.
for spec in "cornell_512_ab0_ps1.hdr|-pj .67|0.1" "cornell_512_ab0_pj0_ps1.hdr|-pj 0|0.05"; do
	IFS='|' read -r file pj lim <<< "$spec"
	"$bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 $pj -ab 0 -w- cornell.rad > "$tmp/$file" || { echo "FAIL $file: qsrpict failed"; fail=1; continue; }
	if out=$("$bin/pcompare" -m 0.02 -c $lim "$file" "$tmp/$file"); then
		echo "ok   cornell/$file: $(echo "$out" | tail -2 | tr '\n' ' ')"
	else
		echo "FAIL cornell/$file: $(echo "$out" | tr '\n' ' ')"; fail=1
	fi
done
exit $fail
