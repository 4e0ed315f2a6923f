# farm_test.sh: what the qsrfarm engine tests share; sourced by tests/cli/farm_parallel.sh and
# farm_slurm.sh. The qsrpict tests' setup (lib/qsrpict_test.sh), and:
#   farm_skip WHY         says the test is skipped and why, and exits 77 (ctest: Skipped)
#   farm_same ENGINE CxR  qsrfarm renders the 128x128 Cornell box (-ab 0, -ps 4) in that grid:
#                         its pixels must be the one render's bytes
#   farm_kill ENGINE      tile 1 of 4 (-ab 1 -aa 0, exact per pixel) is killed (SIGKILL) while
#                         it renders; the farm retries it and the picture is still the one render's
#   farm_ambient ENGINE   -ab 1 with a shared ambient file (first pass, then the tiles) is within the
#                         cache's noise of one process
#   farm_exact ENGINE [selective]  the same with -exact (-ab 1 -ps 4 in 4x4 tiles, -ab 2 -ps 1 in
#                         2x2; with "selective" also the corners mode and the quadtree from -Eg): the
#                         picture is the bytes one process makes with the farm's ambient file
#   farm_interrupt ENGINE qsrfarm itself is stopped (SIGTERM) while tiles render: its tasks end
#                         too, no picture is written and the work folder stays
. "$(dirname "${BASH_SOURCE[0]}")/qsrpict_test.sh"
farm="$bin/qsrfarm"
farm_skip() { echo "SKIPPED: $*"; exit 77; }

one_opts=(-vf cornell.vf -x 128 -y 128 -w-)
"$q" "${one_opts[@]}" cornell.rad >one.hdr

farm_same() {
	local engine=$1 grid=$2 out="$1_$2.hdr"
	if "$farm" -engine "$engine" -tiles "$grid" -o "$out" -- "${one_opts[@]}" cornell.rad 2>"$out.err" &&
		cmp -s <(body one.hdr) <(body "$out"); then
		ok "$engine, $grid tiles: the one render's bytes"
	else
		bad "$engine, $grid tiles: $(tail -n 3 "$out.err")"
	fi
	local n=${grid%x*} m=${grid#*x}
	[ "$(grep -c "^qsrfarm: tile [0-9]* of $((n * m)): done" "$out.err")" -eq $((n * m)) ] &&
		ok "$engine, $grid: every tile reported done" || bad "$engine, $grid: progress: $(head -n 3 "$out.err")"
}

farm_kill() {
	local engine=$1 work="$PWD/kill_$1"
	local o=(-vf cornell.vf -x 64 -y 64 -ab 1 -aa 0 -ad 1024 -n 1 -w-)
	"$q" "${o[@]}" cornell.rad >one_kill.hdr
	"$farm" -engine "$engine" -tiles 2x2 -work "$work" -keep -o "kill_$engine.hdr" -- "${o[@]}" cornell.rad 2>"kill_$engine.err" &
	local fp=$! i pid=
	for i in $(seq 1 1000); do
		[ -s "$work/tile_1.pid" ] && pid=$(cat "$work/tile_1.pid") && break
		sleep 0.02
	done
	sleep 0.1 # into the tile
	if [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; then ok "$engine: tile 1 killed while it rendered (pid $pid)"; else bad "$engine: tile 1 ended before it could be killed"; fi
	wait "$fp"
	local rc=$?
	if [ $rc -eq 0 ] && cmp -s <(body one_kill.hdr) <(body "kill_$engine.hdr"); then
		ok "$engine: the killed tile was retried; the picture is the one render's bytes"
	else
		bad "$engine: after the kill: rc $rc, $(tail -n 3 "kill_$engine.err")"
	fi
	grep -q "^qsrfarm: tile 1 of 4: failed" "kill_$engine.err" && ok "$engine: the failure of tile 1 was reported" ||
		bad "$engine: no failure reported for tile 1: $(cat "kill_$engine.err")"
	# The merge refuses the set without a tile: its own error, nothing written.
	rm -f "$work/tile_2.hdr"
	"$bin/qsrmerge" -o missing.hdr "$work"/tile_[013].hdr 2>err.txt
	rc=$?
	[ $rc -eq 1 ] && [ "$(cat err.txt)" = "qsrmerge: fatal - a tile is missing: pixel (0, 32) of the 64x64 picture is in none of the 3 tiles (1024 pixels in none)" ] &&
		[ ! -e missing.hdr ] && ok "$engine: a missing tile: the merge's error, nothing written" || bad "$engine: missing tile: rc $rc $(cat err.txt)"
}

# The processes whose command line holds TEXT (procps' pgrep may not be installed).
procs_with() {
	local p args
	for p in /proc/[0-9]*; do
		{ mapfile -d '' -t args <"$p/cmdline"; } 2>/dev/null || continue
		[[ "${args[*]}" == *"$1"* ]] && echo "${p#/proc/}"
	done
}

farm_interrupt() {
	local engine=$1 work="$PWD/int_$1" i
	local o=(-vf cornell.vf -x 64 -y 64 -ab 1 -aa 0 -ad 4096 -n 1 -w-)
	"$farm" -engine "$engine" -tiles 2x2 -work "$work" -o "int_$engine.hdr" -- "${o[@]}" cornell.rad 2>"int_$engine.err" &
	local fp=$!
	for i in $(seq 1 1000); do [ -s "$work/tile_0.pid" ] && break; sleep 0.02; done
	kill -TERM "$fp"
	wait "$fp"
	local rc=$? left=
	for i in $(seq 1 50); do # the tasks' processes: none left with the work folder in their command line
		left=$(procs_with "$work/")
		[ -z "$left" ] && break
		sleep 0.1
	done
	if [ $rc -eq 3 ] && [ -z "$left" ] && [ ! -e "int_$engine.hdr" ] && [ -d "$work" ] &&
		grep -q "^qsrfarm: fatal - interrupted; tasks cancelled, work folder kept: $work" "int_$engine.err"; then
		ok "$engine: qsrfarm stopped: its tasks ended, no picture, the work folder kept"
	else
		bad "$engine: interrupt: rc $rc, left: $left, $(tail -n 1 "int_$engine.err")"
	fi
}

farm_ambient() {
	local engine=$1
	# With the ambient cache the tiles share one -af file (a first pass fills it, each tile appends
	# under its lock): not the same bytes (docs/farm.md), but the same picture within the cache's
	# own noise; the file holds the first pass's records and the tiles'.
	local o=(-vf cornell.vf -x 64 -y 64 -ab 1 -w-)
	"$q" "${o[@]}" cornell.rad >one_ab1.hdr
	if "$farm" -engine "$engine" -tiles 2x2 -o ab1_$engine.hdr -- "${o[@]}" -af ab1_$engine.amb cornell.rad 2>ab1_$engine.err &&
		"$bin/pcompare" -m 0.01 -r 0.03 one_ab1.hdr ab1_$engine.hdr >cmp.txt; then
		ok "$engine: -ab 1, shared ambient file: within 1% in the means and 3% rrms4 of one process ($(grep rrms cmp.txt))"
	else
		bad "-ab 1 with a shared ambient file: $(tail -n 2 ab1_$engine.err) $(cat cmp.txt 2>/dev/null)"
	fi
	grep -q "ambient first pass at 8x8 into ab1_$engine.amb" ab1_$engine.err && [ "$(stat -c %s ab1_$engine.amb)" -gt 1000 ] &&
		ok "$engine: the first pass filled the ambient file" || bad "first pass: $(head -n 2 ab1_$engine.err)"
}

exact_case() { # ENGINE GRID qsrpict-options...
	local engine=$1 grid=$2
	shift 2
	local o=(-vf cornell.vf -x 64 -y 64 -w- "$@") tag
	exact_n=$((${exact_n:-0} + 1)) tag="exact_${engine}_$exact_n"
	if "$farm" -engine "$engine" -tiles "$grid" -exact -o "$tag.hdr" -- "${o[@]}" -af "$tag.amb" cornell.rad 2>"$tag.err"; then
		cp "$tag.amb" "$tag.one.amb"
		"$q" "${o[@]}" -af "$tag.one.amb" cornell.rad >"$tag.one.hdr"
		if cmp -s <(body "$tag.hdr") <(body "$tag.one.hdr") && cmp -s "$tag.amb" "$tag.one.amb" &&
			grep -q "^qsrfarm: exact: round [23] added no ambient record" "$tag.err"; then
			ok "$engine: -exact $* in $grid tiles: one process's bytes with the farm's ambient file (rounds after the first: $(grep -c 'every tile again' "$tag.err"))"
		else
			bad "$engine: -exact $* in $grid tiles: not one process's bytes with the same file: $(grep exact "$tag.err" | tr '\n' ' ')"
		fi
	else
		bad "$engine: -exact $* in $grid tiles: $(tail -n 2 "$tag.err")"
	fi
}
farm_exact() {
	# -exact renders the tiles again from the completed file: then one process with that file (which
	# adds nothing to it) makes the same bytes. At -ps 4 a second round traces pixels the first did
	# not (the -pt test follows the values) and may take a third.
	exact_case "$1" 4x4 -ab 1
	exact_case "$1" 2x2 -ab 2 -ps 1
	[ "${2:-}" = selective ] || return 0
	# The selective modes from a traced guide (the first pass renders every pixel, without it); the
	# quadtree without its anchors (with them qsrfarm refuses -exact: a tile chooses its own).
	exact_case "$1" 2x2 -ab 1 -Eg 4 -Em corners
	exact_case "$1" 2x2 -ab 1 -Eg 4 -Em quadtree -Ea 0
}
