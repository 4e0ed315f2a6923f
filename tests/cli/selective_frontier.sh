#!/bin/bash
# selective_frontier.sh: bench/selective_frontier.sh in quick mode at 64x64 on the thin-feature
# scene with two methods (-ps sweeps and -Em corners), warm and cold: the table has its columns,
# every error is finite, each setting's full render is measured against itself (FLIP 0) and traces
# the most primary rays (one per pixel), rpict's default point is there, and the summary and plots
# are written (and report.py makes a section of them); a second run into the same folder refuses
# to replace the table.
set -u
BIN=${QSR_BIN:?}; SRC=${QSR_SRC:?}
for t in qsrpict snapshot imgcmp genbox xform; do
	[ -x "$BIN/$t" ] || { echo "selective_frontier: SKIPPED: $t is not built in this configuration"; exit 0; }
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
# Few ambient divisions: the cache's cost is not what this checks.
run() { bash "$SRC/bench/selective_frontier.sh" -q -x 64 -s thin -m "ps corners" -n 2 -p "-ad 32 -as 8 -ar 16" -o "$tmp/out" "$BIN"; }
run > "$tmp/log" 2>&1 || { bad "the benchmark failed: $(tail -n 5 "$tmp/log")"; exit 1; }
t=$tmp/out/frontier.tsv
want="scene setting method budget wall_s cpu_s primary_rays flip_mean flip_above_0.1 guide_s qsrpict_s nconv_s options"
[ "$(head -n 1 "$t" | tr '\t' ' ')" = "$want" ] && ok "columns: $want" || bad "columns: $(head -n 1 "$t")"
# Quick mode: ps 4:.05 and 8:.1, corners twice, plus the full render, in each of two settings.
[ "$(tail -n +2 "$t" | wc -l)" = 10 ] && ok "10 points" || bad "$(tail -n +2 "$t" | wc -l) points, want 10"
[ "$(tail -n +2 "$t" | cut -f2 | sort -u | tr '\n' ' ')" = "cold warm " ] && ok "warm and cold" || bad "settings: $(cut -f2 "$t" | sort -u)"
awk -F'\t' 'NR > 1 { for (i = 5; i <= 12; ++i) if ($i !~ /^[0-9]+(\.[0-9]*)?(e[-+]?[0-9]+)?$/) exit 1 }' "$t" &&
	ok "every time, ray count and error is a finite number" || bad "a non-number in the table"
awk -F'\t' 'NR > 1 && $3 != "full" && !($8 > 0 && $8 < 1 && $9 >= 0 && $9 <= 1) { exit 1 }' "$t" &&
	ok "every other point has an error in (0, 1)" || bad "an error out of range"
awk -F'\t' 'NR > 1 && $3 == "full" { n++; if ($8 != 0 || $9 != 0) exit 1 } END { exit n != 2 }' "$t" &&
	ok "the full renders (references) have FLIP 0" || bad "full rows: $(awk -F'\t' '$3 == "full"' "$t")"
for s in warm cold; do
	full=$(awk -F'\t' -v s=$s '$2 == s && $3 == "full" { print $7 }' "$t")
	most=$(awk -F'\t' -v s=$s 'NR > 1 && $2 == s && $3 != "full" && $7 > m { m = $7 } END { print m + 0 }' "$t")
	[ "$full" = 4096 ] && [ "$most" -lt "$full" ] && ok "$s: -ps 1 traces the most primary rays ($full > $most)" ||
		bad "$s: full $full primary rays, the most of the others $most"
done
awk -F'\t' '$3 == "ps" && $4 == "4:.05" && $13 == "-ps 4 -pt .05" { n++ } END { exit n != 2 }' "$t" &&
	ok "rpict's default point in both settings" || bad "no -ps 4 -pt .05 rows"
awk -F'\t' '$3 == "corners" && $10 > 0 && $11 > 0 && $5 >= $10 + $11 - 0.0015 { n++ } END { exit n != 4 }' "$t" &&
	ok "a guided point's wall time holds snapshot's and qsrpict's" || bad "corners times: $(awk -F'\t' '$3 == "corners"' "$t")"
grep -q "^| thin | warm | FLIP " "$tmp/out/summary.md" && grep -q "^| corners | " "$tmp/out/summary.md" &&
	ok "summary.md answers the goal per setting and per method" || bad "summary.md: $(head -n 20 "$tmp/out/summary.md")"
if command -v gnuplot > /dev/null; then
	for f in frontier_thin_warm.png frontier_thin_cold.svg; do
		[ -s "$tmp/out/$f" ] && ok "plot $f" || bad "no plot $f"
	done
fi
# A report folder holding the frontier gets its summary as a section, the plots linked inside it.
mkdir -p "$tmp/rep" && cp -r "$tmp/out" "$tmp/rep/frontier"
python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); import report; print("\n".join(report.frontier_section(sys.argv[2])))' \
	"$SRC/scripts" "$tmp/rep" > "$tmp/section.md" 2>&1
grep -q "^## The frontier" "$tmp/section.md" && grep -q "^| thin | cold | FLIP " "$tmp/section.md" &&
	{ ! command -v gnuplot > /dev/null || grep -q "(frontier/frontier_thin_cold.png)" "$tmp/section.md"; } &&
	ok "report.py's frontier section" || bad "report.py's section: $(head -n 3 "$tmp/section.md")"
before=$(md5sum < "$t")
if run > "$tmp/log2" 2>&1; then bad "a second run replaced the table"; else
	grep -q "frontier.tsv exists" "$tmp/log2" && [ "$(md5sum < "$t")" = "$before" ] && ok "an existing table is never replaced" ||
		bad "second run: $(cat "$tmp/log2")"
fi
exit $fail
