#!/bin/bash
# selective_frontier.sh: issue 16's fair test. For each scene, the full -ps 1 reference (its -af
# ambient file kept), then every method's budget swept with a warm cache (each run reads a copy of
# the reference's ambient file) and a cold one (a fresh cache), each point measured by wall time
# (best of the repeats), CPU time, primary rays and HDR-FLIP (mean, share of pixels above 0.1)
# against the reference. Writes frontier.tsv, summary.txt (the issue's goal, answered) and the
# error-against-wall and error-against-rays plots (bench/frontier_summary.py, gnuplot).
#   bench/selective_frontier.sh [-x size] [-a ab] [-s "room thin"] [-r repeats] [-n threads]
#       [-j pj] [-p "rpict options"] [-c "warm cold"] [-m "methods"] [-b "method=budgets"]...
#       [-J jobs] [-o outdir] [-q] [bindir]
# -q: quick mode (one or two budgets per method, one repeat). -m picks methods by name from the
# table below; -b replaces one method's budgets (e.g. -b "corners=0.4:8:1:0.1"). -J N: the error
# metrics (imgcmp, the slow part at 1024x1024) run beside the renders, N processes at a time, on
# one thread each (default 0: after each setting's renders, never beside a timed run). -p: options given to every qsrpict run (e.g. "-ad 256"). The warm points are
# measured against the full render with the warm cache (so only sampling and reconstruction
# differ), the cold points against the reference; the two full renders' distance is reported.
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${QSR_BIN:-$src/build/bin}
size=1024 ab=1 scenes="room thin" reps=3 threads=$(nproc) pj=0 settings="warm cold" pick= out= quick=0 popts= jobs=0
declare -A over
usage="usage: $0 [-x size] [-a ab] [-s scenes] [-r repeats] [-n threads] [-j pj] [-p opts] [-c \"warm cold\"] [-m methods] [-b method=budgets] [-J jobs] [-o outdir] [-q] [bindir]"
while getopts "x:a:s:r:n:j:p:c:m:b:J:o:q" opt; do
	case $opt in
	x) size=$OPTARG ;; a) ab=$OPTARG ;; s) scenes=$OPTARG ;; r) reps=$OPTARG ;; n) threads=$OPTARG ;;
	j) pj=$OPTARG ;; p) popts=$OPTARG ;; c) settings=$OPTARG ;; m) pick=$OPTARG ;; o) out=$OPTARG ;; q) quick=1 ;;
	b) [[ $OPTARG == *=* ]] || { echo "$usage" >&2; exit 1; }; over[${OPTARG%%=*}]=${OPTARG#*=} ;;
	J) jobs=$OPTARG ;;
	*) echo "$usage" >&2; exit 1 ;;
	esac
done
shift $((OPTIND - 1))
[ $# -le 1 ] || { echo "$usage" >&2; exit 1; }
[ $# = 1 ] && bin=$1
fatal() { echo "selective_frontier.sh: $*" >&2; exit 1; }
for t in qsrpict imgcmp; do [ -x "$bin/$t" ] || fatal "no $bin/$t (build it, or give the bindir)"; done
[ "$quick" = 1 ] && reps=1
# Without indirect light there is no cache to warm: one setting.
[ "$ab" = 0 ] && settings=cold
bin=$(cd "$bin" && pwd)

# The methods, one line each: name | guide (snap: snapshot's edge map, in the method's time; -:
# none) | budgets | quick budgets | qsrpict options | nconv options (-: none). A budget is fields
# separated by ':' that replace {1}, {2}, ... in the options; {G} is the guide file. Points of
# methods with the same qsrpict options share one render (its time counts in each).
# A new method (a guide the core traces itself, say) is one more line.
methods_table=$(cat <<'EOF'
ps       | -    | 2:.02 2:.05 2:.1 2:.2 4:.02 4:.05 4:.1 4:.2 8:.02 8:.05 8:.1 8:.2 16:.02 16:.05 16:.1 16:.2 | 4:.05 8:.1 | -ps {1} -pt {2} | -
qt_nc    | snap | 0.05:4:1 0.1:8:1 0.4:16:1 | 0.1:8:1 | -E {G} -Em quadtree -Et {1} -Ex {2} -En {3} | -M nc
qt_vnc   | snap | 0.05:4:1 0.1:8:1 0.4:16:1 | 0.1:8:1 | -E {G} -Em quadtree -Et {1} -Ex {2} -En {3} | -M vnc
qt_ea    | snap | 0.05:4:1 0.1:8:1 0.4:16:1 | 0.1:8:1 | -E {G} -Em quadtree -Et {1} -Ex {2} -En {3} | -M ea -e {G} -et {1}
qtd_ea   | snap | 0.1:8:1:0.05 0.1:8:1:0.1 0.4:16:1:0.1 | 0.1:8:1:0.1 | -E {G} -Em quadtree -Et {1} -Ex {2} -En {3} -Ed {4} | -M ea -e {G} -et {1}
corners  | snap | 0.4:4:1:0.05 0.4:8:1:0.05 0.4:8:1:0.1 0.4:16:1:0.1 0.4:16:1:0.2 1.6:16:1:0.1 1.6:32:1:0.2 | 0.4:8:1:0.1 1.6:16:1:0.1 | -E {G} -Em corners -Et {1} -Ex {2} -En {3} -Ed {4} | -
adaptive | snap | 0.05 0.2 0.8 | 0.2 | -E {G} -Em adaptive -Et {1} | -
qt_dt1   | snap | 0.05:4:1 0.1:8:1 0.4:16:1 | 0.1:8:1 | -E {G} -Em quadtree -Et {1} -Ex {2} -En {3} | -M dt1 -e {G} -et {1}
eg_corners | -  | 4:0.4:8:1:0.05 8:0.4:8:1:0.05 8:0.4:8:1:0.1 8:0.4:16:1:0.1 8:1.6:16:1:0.1 | 8:0.4:8:1:0.05 | -Eg {1} -Em corners -Et {2} -Ex {3} -En {4} -Ed {5} | -
ps_eb    | -    | 4:.05:.05 4:.02:.02 8:.05:.05 8:.02:.02 8:.02:.05 16:.02:.02 16:.05:.05 | 8:.02:.02 8:.05:.05 | -ps {1} -pt {2} -Eb {3} | -
eg_corners_eb | - | 8:0.4:8:1:0.05:0.05 8:0.4:16:1:0.05:0.05 8:0.4:16:1:0.02:0.02 | 8:0.4:16:1:0.05:0.05 | -Eg {1} -Em corners -Et {2} -Ex {3} -En {4} -Ed {5} -Eb {6} | -
EOF
)
trim() { sed 's/^ *//; s/ *$//' <<< "$1"; }
field() { trim "$(cut -d'|' -f"$2" <<< "$1")"; }
names=$(while IFS= read -r l; do field "$l" 1; done <<< "$methods_table")
if [ -n "$pick" ]; then
	for m in $pick; do grep -qx -- "$m" <<< "$names" || fatal "unknown method \"$m\" (the methods: $(echo $names))"; done
else
	pick=$names
fi
for m in "${!over[@]}"; do grep -qx -- "$m" <<< "$names" || fatal "-b: unknown method \"$m\""; done
# The table's lines of the methods picked, in the table's order.
picked=$(while IFS= read -r l; do tr ' ' '\n' <<< "$pick" | grep -qx -- "$(field "$l" 1)" && echo "$l"; done <<< "$methods_table")
use_snap=0
while IFS= read -r l; do
	[ "$(field "$l" 2)" = snap ] && use_snap=1
	[ "$(field "$l" 6)" != - ] && { [ -x "$bin/nconv" ] || fatal "no $bin/nconv for $(field "$l" 1)"; }
done <<< "$picked"
[ $use_snap = 0 ] || [ -x "$bin/snapshot" ] || fatal "no $bin/snapshot for the guided methods (build with -DQSR_SNAPSHOT=ON, or pick others with -m)"

[ -n "$out" ] || out=$src/bench/out/frontier_${size}_ab$ab
mkdir -p "$out" || fatal "cannot make $out"
out=$(cd "$out" && pwd)
table=$out/frontier.tsv
[ -e "$table" ] && fatal "$table exists (never replaced: remove it or give another -o)"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
commit=$(git -C "$src" rev-parse --short HEAD 2> /dev/null || echo unknown)
git -C "$src" diff --quiet HEAD 2> /dev/null || commit="$commit (with changes)"

# timed NAME AMB command...: runs it $reps times (outputs and a fresh copy of the ambient file AMB
# made before each run, - for none), keeps the best wall time and that run's CPU time in NAME.time
# ("wall cpu"), its stderr in NAME.err; a failed run stops the benchmark.
timed() {
	local name=$1 amb=$2; shift 2
	local best= cpu= i w u s
	for ((i = 0; i < reps; ++i)); do
		rm -f "$name".hdr "$name".amb
		[ "$amb" != - ] && cp "$amb" "$name".amb
		/usr/bin/time -f "%e %U %S" -o "$name".tm "$@" 2> "$name".err ||
			fatal "failed: $* ($(tail -n 3 "$name".err | tr '\n' ' '))"
		read -r w u s < "$name".tm
		if [ -z "$best" ] || awk -v a="$w" -v b="$best" 'BEGIN { exit !(a < b) }'; then
			best=$w cpu=$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.3f", u + s }')
		fi
	done
	echo "$best $cpu" > "$name".time
}
# measure SCENE SETTING SDIR SCENEDIR: every picture of the setting against the setting's full
# render (cold: the reference) by imgcmp (no Yee: FLIP only), joined to the rows into SDIR/table;
# for the warm setting, also how far the warm cache alone moves a full render (SDIR/note).
measure() {
	local scene=$1 setting=$2 sdir=$3 d=$4 n=$threads
	cut -f10 "$sdir/rows" > "$sdir/pics"
	if [ "$jobs" -gt 0 ]; then
		# Pictures a few at a time, $jobs processes of one thread at once.
		n=1
		split -l 4 "$sdir/pics" "$sdir/pics."
		ls "$sdir"/pics.?? | xargs -P "$jobs" -I{} sh -c '"$1" -j -ny -ft 0.1 -n 1 "$2" $(cat "$3") > "$3.json" 2> "$3.err"' _ "$bin/imgcmp" "$sdir/full.hdr" {} ||
			fatal "imgcmp failed: $(cat "$sdir"/pics.??.err | head -n 2)"
		cat "$sdir"/pics.??.json > "$sdir/cmp.json"
	else
		"$bin/imgcmp" -j -ny -ft 0.1 -n "$n" "$sdir/full.hdr" $(cat "$sdir/pics") > "$sdir/cmp.json" 2> "$sdir/cmp.err" ||
			fatal "imgcmp failed: $(head -n 2 "$sdir/cmp.err")"
	fi
	sed -n 's/.*"test": "\([^"]*\)".*"flip_mean": \([^,]*\), "flip_share_above": \([^,]*\),.*/\1\t\2\t\3/p' "$sdir/cmp.json" > "$sdir/err.tsv"
	[ "$(wc -l < "$sdir/err.tsv")" = "$(wc -l < "$sdir/rows")" ] || fatal "imgcmp measured $(wc -l < "$sdir/err.tsv") of $(wc -l < "$sdir/rows") pictures"
	# rows: method budget wall cpu rays guide qsrpict nconv options picture
	awk -F'\t' -v OFS='\t' -v s="$scene" -v st="$setting" 'NR == FNR { m[$1] = $2; f[$1] = $3; next }
		{ if (!($10 in m) || m[$10] == "null") { print "selective_frontier: no FLIP for " $10 > "/dev/stderr"; exit 1 }
		  print s, st, $1, $2, $3, $4, $5, m[$10], f[$10], $6, $7, $8, $9 }' "$sdir/err.tsv" "$sdir/rows" > "$sdir/table.tmp" ||
		fatal "errors missing for $scene $setting"
	if [ "$setting" = warm ]; then
		"$bin/imgcmp" -j -ny -ft 0.1 -n "$n" "$d/ref.hdr" "$sdir/full.hdr" 2> /dev/null |
			sed -n 's/.*"flip_mean": \([^,]*\), "flip_share_above": \([^,]*\),.*/\1 \2/p' |
			awk -v s="$scene" '{ printf "- %s: the warm full render against the cold reference: FLIP %.4f, %.2f%% of pixels above 0.1 (the warm cache alone)\n", s, $1, 100 * $2 }' > "$sdir/note"
	fi
	mv "$sdir/table.tmp" "$sdir/table"
	echo "selective_frontier: $scene $setting: errors measured"
}
order=()
primary() { sed -n 's/.*rays: \([0-9]*\) primary.*/\1/p' "$1" | tail -n 1; }

printf "scene\tsetting\tmethod\tbudget\twall_s\tcpu_s\tprimary_rays\tflip_mean\tflip_above_0.1\tguide_s\tqsrpict_s\tnconv_s\toptions\n" > "$table.tmp"
echo "selective_frontier: ${size}x${size} -ab $ab -pj $pj, $threads threads, best of $reps, $(uname -n), $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "selective_frontier: methods: $(echo $pick); settings: $settings"
for scene in $scenes; do
	sd=$src/scenes/$scene
	[ -f "$sd/$scene.rad" ] && [ -f "$sd/$scene.vf" ] || fatal "no scene $sd/$scene.rad with $scene.vf"
	d=$work/$scene; mkdir -p "$d"; cd "$sd" || fatal "cannot enter $sd"
	V="-vf $scene.vf -x $size -y $size -pj $pj -ab $ab -n $threads -w- -t 100000 $popts"
	# The reference: every pixel, its ambient file kept for the warm runs (the last repeat's).
	timed "$d/ref" - "$bin/qsrpict" $V -ps 1 -af "$d/ref.amb" -o "$d/ref.hdr" "$scene.rad"
	cp "$d/ref.amb" "$d/warm.amb" 2> /dev/null || : > "$d/warm.amb"
	echo "selective_frontier: $scene: reference $(cut -d' ' -f1 "$d/ref.time") s, $(primary "$d/ref.err") primary rays"
	guide=-
	if [ $use_snap = 1 ]; then
		# Snapshot's edge magnitudes (-Et 0), so that each run picks its edges with its own -Et.
		timed "$d/snap" - "$bin/snapshot" -vf "$scene.vf" -x "$size" -y "$size" -Et 0 -E "$d/snap.hdr" "$scene.rad"
		guide=$d/snap.hdr
	fi
	for setting in $settings; do
		sdir=$d/$setting; mkdir -p "$sdir"
		amb=-; [ "$setting" = warm ] && amb=$d/warm.amb
		rows=$sdir/rows; : > "$rows"
		# The full render in this setting: cold, it is the reference itself.
		if [ "$setting" = cold ]; then
			cp "$d/ref.hdr" "$sdir/full.hdr"; cp "$d/ref.time" "$sdir/full.time"; cp "$d/ref.err" "$sdir/full.err"
		else
			timed "$sdir/full" "$amb" "$bin/qsrpict" $V -ps 1 $([ "$amb" != - ] && echo -af "$sdir/full.amb") -o "$sdir/full.hdr" "$scene.rad"
		fi
		read -r w c < "$sdir/full.time"
		printf "full\tps1\t%s\t%s\t%s\t0\t%s\t0\t-ps 1\t%s\n" "$w" "$c" "$(primary "$sdir/full.err")" "$w" "$sdir/full.hdr" >> "$rows"
		n=0
		while IFS= read -r line; do
			name=$(field "$line" 1)
			gk=$(field "$line" 2) budgets=$(field "$line" 3) qopts=$(field "$line" 5) nopts=$(field "$line" 6)
			[ "$quick" = 1 ] && budgets=$(field "$line" 4)
			[ -n "${over[$name]+set}" ] && budgets=${over[$name]}
			for b in $budgets; do
				o=$qopts no=$nopts i=1
				for f in $(tr ':' ' ' <<< "$b"); do o=${o//\{$i\}/$f} no=${no//\{$i\}/$f}; i=$((i + 1)); done
				o=${o//\{G\}/$guide} no=${no//\{G\}/$guide}
				# One render per distinct qsrpict option string (shared by the nconv variants).
				key=$(md5sum <<< "$o" | cut -c1-12)
				r=$sdir/q_$key
				if [ ! -f "$r.time" ]; then
					af=; [ "$amb" != - ] && af="-af $r.amb"
					timed "$r" "$amb" "$bin/qsrpict" $V $o $af -o "$r.hdr" "$scene.rad"
				fi
				read -r qw qc < "$r.time"
				gw=0 gc=0 nw=0 nc=0 pic=$r.hdr
				[ "$gk" = snap ] && read -r gw gc < "$d/snap.time"
				if [ "$no" != - ]; then
					n=$((n + 1)); pic=$sdir/n_$n.hdr
					timed "$sdir/n_$n" - "$bin/nconv" -n "$threads" $no -o "$sdir/n_$n.hdr" "$r.hdr"
					read -r nw nc < "$sdir/n_$n.time"
				fi
				printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$name" "$b" \
					"$(awk -v a="$gw" -v b="$qw" -v c="$nw" 'BEGIN { printf "%.3f", a + b + c }')" \
					"$(awk -v a="$gc" -v b="$qc" -v c="$nc" 'BEGIN { printf "%.3f", a + b + c }')" \
					"$(primary "$r.err")" "$gw" "$qw" "$nw" \
					"$(sed "s|$guide|guide|g" <<< "$o$([ "$no" != - ] && echo " | nconv $no")")" "$pic" >> "$rows"
			done
		done <<< "$picked"
		echo "selective_frontier: $scene $setting: $(wc -l < "$rows") points rendered"
		if [ "$jobs" -gt 0 ]; then
			measure "$scene" "$setting" "$sdir" "$d" > "$sdir/measure.log" 2>&1 &
		else
			measure "$scene" "$setting" "$sdir" "$d" || exit 1
		fi
		order+=("$sdir")
	done
done
wait
for s in "${order[@]}"; do
	[ -f "$s/table" ] || fatal "no errors for $s: $(tail -n 2 "$s/measure.log" 2> /dev/null)"
	cat "$s/table" >> "$table.tmp"
	cat "$s/note" >> "$work/notes.md" 2> /dev/null
done
{
	echo "- ${size}x${size} \`-ab $ab -pj $pj $popts\`, $threads threads, best wall time of $reps; $(uname -n), $(date -u '+%Y-%m-%d'), qsr $commit"
	cat "$work/notes.md" 2> /dev/null
} > "$out/notes.md.tmp"
mv "$table.tmp" "$table"
mv "$out/notes.md.tmp" "$out/notes.md"
echo "selective_frontier: table $table"
python3 "$src/bench/frontier_summary.py" "$table" "$out" || fatal "frontier_summary.py failed"
