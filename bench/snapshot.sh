#!/bin/bash
# snapshot.sh: snapshot's speed from one run (docs/snapshot.md): the 512x512 Cornell box, whole process
# (scene read, GL context, shadow maps, draw, edge map, writing preview + edge map + G-buffer),
# with snapshot's own breakdown (-t 1), against the goals: under 0.2 s, and under 3% of a full
# qsrpict render of the same view at -ab 1. Best and median of 7 runs; wall and CPU seconds.
# Set SKIP_QSRPICT=1 to leave out the (long) -ab 1 render.
set -eu
bin=${1:-$(dirname "$0")/../build/bin}
bin=$(cd "$bin" && pwd)
cd "$(dirname "$0")/../tests/data/reference/cornell"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (other work inflates wall times)"
runs=7
walls=(); cpus=()
for i in $(seq $runs); do
	rm -f "$tmp"/p.hdr "$tmp"/e.png "$tmp"/g.exr
	t=$( { /usr/bin/time -f "%e %U %S" "$bin/snapshot" -w- -t 1 -vf cornell.vf -x 512 -y 512 \
		-o "$tmp/p.hdr" -E "$tmp/e.png" -G "$tmp/g.exr" cornell.rad; } 2>&1)
	walls+=("$(echo "$t" | tail -1 | awk '{print $1}')")
	cpus+=("$(echo "$t" | tail -1 | awk '{print $2+$3}')")
	[ "$i" -eq "$runs" ] && echo "$t" | grep '^snapshot:' | grep -v 'times (s)' | sed 's/^/  /'
	echo "$t" | grep 'times (s)' >> "$tmp/times"
done
# Each step's best and median over the runs (one run's figures swing with other load).
awk '{ sub(/.*times \(s\): /, ""); gsub(/shadow maps/, "shadow_maps"); gsub(/env maps/, "env_maps");
       gsub(/edge map/, "edge_map"); n = split($0, f, /  */)
       for (k = 1; k + 1 <= n; k += 2) { name[k] = f[k]; v[k, NR] = f[k + 1] } nf = n }
     END { line = "  steps (ms, best/median of " NR "):"
           for (k = 1; k + 1 <= nf; k += 2) {
               m = 0; for (r = 1; r <= NR; ++r) a[++m] = v[k, r]
               for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] < a[i]) { x = a[i]; a[i] = a[j]; a[j] = x }
               nm = name[k]; gsub(/_/, " ", nm)
               line = line sprintf(" %s %.1f/%.1f", nm, 1000 * a[1], 1000 * a[int((m + 1) / 2)]) }
           print line }' "$tmp/times"
sorted=$(printf '%s\n' "${walls[@]}" | sort -g)
best=$(echo "$sorted" | head -1); median=$(echo "$sorted" | sed -n "$(( (runs + 1) / 2 ))p")
cpu=$(printf '%s\n' "${cpus[@]}" | sort -g | sed -n "$(( (runs + 1) / 2 ))p")
printf 'snapshot, Cornell 512x512, preview + edge map + G-buffer, whole process:\n'
printf '  best %.3f s, median %.3f s wall; median %.3f s CPU (goal: under 0.2 s)\n' "$best" "$median" "$cpu"
if [ "${SKIP_QSRPICT:-0}" != 1 ] && [ -x "$bin/qsrpict" ]; then
	q=$( { /usr/bin/time -f "%e" "$bin/qsrpict" -w- -vf cornell.vf -x 512 -y 512 -ab 1 cornell.rad > "$tmp/q.hdr"; } 2>&1 | tail -1)
	printf '  qsrpict -ab 1 (default -ps 4), same view: %.2f s wall; snapshot is %.2f%% of it (goal: under 3%%)\n' \
		"$q" "$(echo "$median $q" | awk '{print 100 * $1 / $2}')"
fi
