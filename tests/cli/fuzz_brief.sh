#!/bin/bash
# fuzz_brief.sh: builds the libFuzzer targets with clang (sanitizers on) and runs each briefly from its
# seed corpus. A crash, a sanitizer report or a NaN trap fails the test. Skipped (pass) without clang.
set -u
src=${QSR_SRC:?}
command -v clang++ >/dev/null || { echo "clang++ not installed: fuzz targets not run"; exit 0; }
build=${QSR_FUZZ_BUILD:-$src/build-fuzz}
cmake -S "$src" -B "$build" -DQSR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DQSR_SNAPSHOT=OFF -DQSR_RECON=OFF >/dev/null || exit 1
cmake --build "$build" -j2 --target scene_fuzz picture_fuzz cal_fuzz dat_fuzz octree_fuzz >/dev/null || exit 1
fail=0
for f in scene_fuzz picture_fuzz cal_fuzz dat_fuzz octree_fuzz; do
	work=$(mktemp -d)
	if "$build/bin/$f" -max_total_time=${QSR_FUZZ_SECONDS:-15} -rss_limit_mb=2048 "$work" "$src/tests/fuzz/seeds-$f" > "$work/log" 2>&1; then
		echo "ok   $f: $(grep -o 'Done [0-9]* runs' "$work/log")"
	else
		echo "FAIL $f"; tail -30 "$work/log"; fail=1
	fi
	rm -rf "$work"
done
exit $fail
