#!/bin/bash
# frontier_summary.sh: bench/frontier_summary.py on a table of known points: the target is -ps 4
# -pt .05, the cheapest -ps reaching it is the fastest point at or below both its errors, the best
# selective point and its ratios, the goal met or not, the points a -ps point beats, each method's
# ratios, and the refusals (a non-finite value, an existing summary).
set -u
SRC=${QSR_SRC:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
h="scene\tsetting\tmethod\tbudget\twall_s\tcpu_s\tprimary_rays\tflip_mean\tflip_above_0.1\tguide_s\tqsrpict_s\tnconv_s\toptions"
# row SETTING METHOD BUDGET WALL RAYS FLIP SHARE
row() { printf "s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t0\t%s\t0\topts\n" "$1" "$2" "$3" "$4" "$4" "$5" "$6" "$7" "$4"; }
{
	printf "$h\n"
	row warm full ps1 10 1000 0 0
	row warm ps 4:.05 4 400 0.01 0.02
	row warm ps 2:.05 6 600 0.005 0.01
	row warm ps 8:.1 3 300 0.02 0.04
	row warm A 0.1 2 150 0.009 0.015   # reaches: 0.375 of the rays, 0.5 of the time
	row warm B 0.2 5 500 0.008 0.01    # reaches, slower than -ps 4, beaten by none
	row warm C x 5 450 0.03 0.05       # beaten by -ps 4 on both axes
	row cold full ps1 10 1000 0 0
	row cold ps 4:.05 4 400 0.01 0.02
	row cold ps 2:.05 3.5 500 0.009 0.019
	row cold A 0.1 3 300 0.0095 0.018  # reaches: 0.6 of the rays of -ps 2, 0.857 of its time
	row cold C x 5 450 0.03 0.05
} > "$tmp/t.tsv"
mkdir "$tmp/o"
python3 "$SRC/bench/frontier_summary.py" "$tmp/t.tsv" "$tmp/o" > "$tmp/out.md" 2> "$tmp/err" || bad "failed: $(cat "$tmp/err")"
s=$tmp/o/summary.md
cmp -s "$s" "$tmp/out.md" && ok "summary.md is what it prints" || bad "summary.md differs from stdout"
grep -qF '| s | warm | FLIP 0.0100, 2.00% | `ps 4:.05` 400 rays, 4.00 s | `A 0.1` 150 rays, 2.00 s | 0.38 | 0.50 | 0.50 | met |' "$s" &&
	ok "warm: -ps 4 is the cheapest -ps, A meets the goal" || bad "warm: $(grep '^| s | warm' "$s")"
grep -qF '| s | cold | FLIP 0.0100, 2.00% | `ps 2:.05` 500 rays, 3.50 s | `A 0.1` 300 rays, 3.00 s | 0.60 | 0.86 | 0.86 | not met |' "$s" &&
	ok "cold: the faster -ps 2 is the cheapest reaching it, A misses the goal" || bad "cold: $(grep '^| s | cold' "$s")"
grep -qF 'A 0/1 (rays 0/1), B 0/1 (rays 0/1), C 1/1 (rays 1/1).' "$s" && ok "warm: only C is beaten by a -ps point" ||
	bad "beaten: $(grep 'beaten' "$s" | head -n 1)"
grep -qF '| A | 0.38, 0.50 | 0.60, 0.86 | no |' "$s" && grep -qF '| C | does not reach | does not reach | yes |' "$s" &&
	ok "per method: A never worse than -ps, C worse" || bad "per method: $(grep '^| [ABC] |' "$s")"
grep -qF '| B | 0.2 | 500 | 5.00 | 5.00 | 0.0080 | 1.00% |' "$s" && ok "the table of every point" || bad "every point: $(grep '^| B |' "$s")"
python3 "$SRC/bench/frontier_summary.py" "$tmp/t.tsv" "$tmp/o" > /dev/null 2> "$tmp/err2" && bad "replaced summary.md" ||
	{ grep -q "summary.md exists" "$tmp/err2" && ok "an existing summary is never replaced" || bad "$(cat "$tmp/err2")"; }
sed 's/\t0.03\t/\tnan\t/' "$tmp/t.tsv" > "$tmp/nan.tsv"; mkdir "$tmp/o2"
python3 "$SRC/bench/frontier_summary.py" "$tmp/nan.tsv" "$tmp/o2" > /dev/null 2> "$tmp/err3" && bad "took a NaN" ||
	{ grep -q "flip_mean is not finite" "$tmp/err3" && [ ! -e "$tmp/o2/summary.md" ] && ok "a NaN is refused: $(cat "$tmp/err3")" || bad "NaN: $(cat "$tmp/err3")"; }
exit $fail
