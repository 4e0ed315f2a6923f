#!/bin/bash
# soak.sh: qsrpict on random valid scenes (bench/gen_scene.py, seeded) under a memory limit.
#
#   bash bench/soak.sh [qsr-bin]      N (default 200) renders at 64x64, seeds SEED0.. (default 1)
#
# Fails if any render crashes, ends in an internal error, exceeds the limit (MEM_KB, default 2 GB of
# address space), or writes a NaN/Inf pixel (imgcmp counts them); every 40th scene also runs under
# valgrind (definitely lost bytes are a leak); every 10th -ab 0 scene is killed (SIGKILL) at a
# random moment and recovered with -ro, which must give the same pixels as the uninterrupted run.
# Prints the peak RSS of the renders (first and last quarter) so growth over the run shows.
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$top/build/bin}" && pwd)
n=${N:-200}
seed0=${SEED0:-1}
mem=${MEM_KB:-2097152}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fail=0 leaks=0 recovered=0 checked=0
bad() { echo "FAIL seed $1: $2"; fail=$((fail + 1)); }
body() { sed '1,/^$/d' "$1" | tail -c +2 | sed 1d; } # pixels after the resolution line
: > rss.txt
for i in $(seq "$seed0" $((seed0 + n - 1))); do
	args=$(python3 "$top/bench/gen_scene.py" "$i" "$tmp") || { bad "$i" "generator failed"; continue; }
	rm -f o.hdr
	(ulimit -v "$mem"; exec /usr/bin/time -f "%M" -o t.txt "$bin/qsrpict" $args -x 64 -y 64 -w- -o o.hdr s.rad) \
		2> err.txt
	rc=$?
	cat t.txt | tail -1 >> rss.txt
	if [ $rc -ge 3 ]; then
		bad "$i" "exit $rc: $(grep -v 'Command' err.txt | tail -1) (qsrpict $args s.rad)"
		continue
	fi
	if [ $rc -ne 0 ]; then
		bad "$i" "refused a valid scene: $(tail -1 err.txt)"
		continue
	fi
	# imgcmp counts non-finite pixels and fails on them; qsrpict warns when a pixel came out non-finite
	if ! "$bin/imgcmp" o.hdr o.hdr > cmp.txt 2>&1 || grep -qi 'nan' cmp.txt || grep -qi 'non-finite' err.txt; then
		bad "$i" "NaN/Inf or unreadable picture: $(tail -1 cmp.txt) $(grep -i 'non-finite' err.txt)"
	fi
	if [ $((i % 40)) -eq 0 ] && command -v valgrind > /dev/null; then
		valgrind -q --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=9 \
			"$bin/qsrpict" $args -x 16 -y 16 -w- -n 2 s.rad > /dev/null 2> vg.txt
		[ $? -eq 9 ] && { bad "$i" "valgrind: $(grep -m1 'lost\|Invalid' vg.txt)"; leaks=$((leaks + 1)); }
		checked=$((checked + 1))
	fi
	if [ $((i % 10)) -eq 0 ] && echo " $args " | grep -q -- ' -ab 0 '; then
		rm -f k.hdr
		"$bin/qsrpict" $args -x 64 -y 64 -w- -o k.hdr s.rad 2> /dev/null &
		pid=$!
		sleep "0.0$((RANDOM % 10))"
		kill -9 $pid 2> /dev/null
		wait $pid 2> /dev/null
		if [ -s k.hdr ]; then
			"$bin/qsrpict" $args -x 64 -y 64 -w- -ro k.hdr s.rad 2> rerr.txt ||
				bad "$i" "-ro after SIGKILL failed: $(tail -1 rerr.txt)"
			cmp -s <(body o.hdr) <(body k.hdr) || bad "$i" "-ro after SIGKILL differs from the uninterrupted run"
			recovered=$((recovered + 1))
		fi
	fi
done
q=$(( (n + 3) / 4 ))
first=$(head -n $q rss.txt | sort -n | tail -1)
last=$(tail -n $q rss.txt | sort -n | tail -1)
echo "soak: $n scenes, $fail failures; peak RSS first quarter ${first} KB, last quarter ${last} KB;" \
	"$checked under valgrind ($leaks leaking); $recovered recovered after SIGKILL"
[ $fail -eq 0 ]
