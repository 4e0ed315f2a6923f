#!/bin/bash
# fuzz_brief.sh: builds the libFuzzer targets with clang (sanitizers on) and runs each briefly from its
# seed corpus. A crash, a sanitizer report or a NaN trap fails the test, and the input that did it is
# printed in base64 (decode it and run the target on it to reproduce). The seed is fixed
# (QSR_FUZZ_SEED), so a run is repeatable up to its time limit. Skipped (pass) without clang.
set -u
src=${QSR_SRC:?}
command -v clang++ >/dev/null || { echo "clang++ not installed: fuzz targets not run"; exit 0; }
build=${QSR_FUZZ_BUILD:-$src/build-fuzz}
cmake -S "$src" -B "$build" -DQSR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DQSR_SNAPSHOT=OFF -DQSR_RECON=OFF >/dev/null || exit 1
cmake --build "$build" -j2 --target scene_fuzz picture_fuzz cal_fuzz dat_fuzz octree_fuzz font_fuzz >/dev/null || exit 1
fail=0
for f in scene_fuzz picture_fuzz cal_fuzz dat_fuzz octree_fuzz font_fuzz; do
	work=$(mktemp -d)
	mkdir "$work/corpus" "$work/found"
	if "$build/bin/$f" -seed=${QSR_FUZZ_SEED:-1} -max_total_time=${QSR_FUZZ_SECONDS:-15} -rss_limit_mb=2048 \
		-artifact_prefix="$work/found/" "$work/corpus" "$src/tests/fuzz/seeds-$f" > "$work/log" 2>&1; then
		echo "ok   $f: $(grep -o 'Done [0-9]* runs' "$work/log")"
	else
		echo "FAIL $f"; tail -30 "$work/log"; fail=1
		for a in "$work"/found/*; do
			[ -f "$a" ] && { echo "input $(basename "$a") (base64):"; base64 -w 0 "$a"; echo; }
		done
	fi
	rm -rf "$work"
done
exit $fail
