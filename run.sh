#!/bin/bash
# run.sh: the README's two commands. On a fresh Debian 12 machine:
#   ./run.sh main   installs what is missing, builds, and runs the main job (the Cornell box pipeline)
#   ./run.sh test   installs what is missing, builds, and runs the test suite
# Other commands: ./run.sh deps | build | bench [name...] | fuzz [seconds]
set -euo pipefail
cd "$(dirname "$0")"
top=$PWD
jobs=$(nproc 2>/dev/null || echo 2)

packages="build-essential cmake pkg-config libopenimageio-dev openimageio-tools libopenexr-dev
 libosmesa6-dev catch2 povray gnuplot-nox clang libclang-rt-14-dev time slurm-wlm munge parallel"

deps() {
	local missing=()
	for p in $packages; do
		dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
	done
	[ ${#missing[@]} -eq 0 ] && return 0
	echo "run.sh: installing ${missing[*]}" >&2
	local sudo=
	[ "$(id -u)" -eq 0 ] || sudo=sudo
	$sudo apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
}

build() {
	cmake -S "$top" -B "$top/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build "$top/build" -j"$jobs"
}

case "${1:-}" in
deps) deps ;;
build) deps; build ;;
test)
	deps; build
	ctest --test-dir "$top/build" -j"$jobs" --output-on-failure --timeout 600
	;;
main)
	deps; build
	if [ -f "$top/scenes/Makefile" ] && grep -q '^main:' "$top/scenes/Makefile"; then
		make -C "$top/scenes" main BIN="$top/build/bin"
	else
		mkdir -p "$top/out"
		cd "$top/tests/data/reference/cornell"
		rm -f "$top/out/cornell.hdr"
		/usr/bin/time -f "%e s wall, %M KB peak" "$top/build/bin/qsrpict" -vf cornell.vf -x 512 -y 512 -ps 1 -ab 0 -t 10 -w- \
			-o "$top/out/cornell.hdr" cornell.rad
		echo "wrote $top/out/cornell.hdr"
	fi
	;;
bench)
	deps; build
	# ./run.sh bench [name...]: the named scripts (bench/NAME.sh), else every one (suite.sh at the
	# suite's 2048 pixels and selective_frontier.sh at 1024 take hours on 2 cores).
	shift
	names=("$@")
	[ ${#names[@]} -eq 0 ] && for b in "$top"/bench/*.sh; do names+=("$(basename "$b" .sh)"); done
	for n in "${names[@]}"; do
		[ -f "$top/bench/$n.sh" ] || { echo "run.sh: no bench/$n.sh" >&2; exit 1; }
		echo "== bench/$n.sh"; bash "$top/bench/$n.sh" "$top/build/bin"
	done
	;;
fuzz)
	secs=${2:-60}
	cmake -S "$top" -B "$top/build-fuzz" -DQSR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DQSR_SNAPSHOT=OFF -DQSR_RECON=OFF >/dev/null
	cmake --build "$top/build-fuzz" -j"$jobs" --target scene_fuzz picture_fuzz
	for f in scene_fuzz picture_fuzz; do
		mkdir -p "$top/build-fuzz/corpus-$f"
		"$top/build-fuzz/bin/$f" -max_total_time="$secs" -rss_limit_mb=2048 "$top/build-fuzz/corpus-$f" "$top/tests/fuzz/seeds-$f"
	done
	;;
*)
	echo "usage: ./run.sh main | test | deps | build | bench | fuzz [seconds]" >&2
	exit 1
	;;
esac
