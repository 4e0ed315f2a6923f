#!/bin/bash
# selective_stream_plan.sh: the plan's own outputs stream: the quadtree's and the adaptive plan's
# pictures (-Eq, -Ep) are written row by row as the plan is made, the rays for another renderer
# (-Er) unit by unit, and their colours (-Ec) read back as the picture is written, for a picture
# 2000 x 19200 pixels under an address-space limit the test sets itself (ulimit -v 300 MB), where
# the plan made whole took 345-660 MB (before 2026-12-22); and the corners mode's -Eq/-Ep, which
# kept a flag a pixel, are written as its frame traces. The guide is a pattern of 128 rows
# repeated: with -pj 0 (samples at the leaves' centres) every output is the small picture's, row
# for row, repeated (the quadtree's border, and the grid row the adaptive plan's bands share,
# taken from a picture of two repeats); with one picture written through OpenImageIO (.png,
# row by row too) the rays and the other picture are the same (selective_tests "[plan_stream]"
# compares the units with the plan made whole).
set -u
guide=$(cd "$(dirname "$0")/lib" && pwd)/tall_guide.py # the pattern below, 128 rows
. "$(dirname "$0")/lib/qsrpict_test.sh"
W=2000 N=150 limit=300000 # KB of address space
# The pattern, 128 rows: a line across, then posts every 128 columns, then nothing; H rows of it
# (and, with a row more, its first row again).
H=$((128 * N))
for h in 128 256 257 $H $((H + 1)); do python3 "$guide" $W $h > g$h.pgm || { bad "guide $h not made"; exit 1; }; done
# Runs qsrpict on a W x $1 picture from guide g$1.pgm; the rest of the arguments are qsrpict's.
sel() {
	local h=$1
	shift
	"$q" -vf cornell.vf -x $W -y $h -pa 0 -pj 0 -n 2 -w- -E g$h.pgm "$@" cornell.rad
}
# The same under the limit.
limited() { (ulimit -v $limit && sel "$@"); }

# The small pictures and rays, and the same with a .png picture (where OpenImageIO writes one).
sel 256 -Er s256.rays -Eq s256q.pgm -Ep s256p.pgm && sel 257 -Em adaptive -Er a257.rays -Eq a257q.pgm -Ep a257p.pgm ||
	bad "small plans"
# A picture's data and size, without the comment that records the command.
data() { tail -n +3 "$1"; }
if sel 256 -Er w256.rays -Eq w256q.png -Ep w256p.pgm 2> /dev/null; then
	cmp -s s256.rays w256.rays && cmp -s <(data s256p.pgm) <(data w256p.pgm) && ok "small quadtree rays and -Ep: the same with -Eq .png" ||
		bad "small quadtree rays or -Ep differ with -Eq .png"
	sel 257 -Em adaptive -Er w257.rays -Ep w257q.png -Eq w257p.pgm &&
		cmp -s a257.rays w257.rays && cmp -s <(data a257q.pgm) <(data w257p.pgm) && ok "small adaptive rays and -Eq: the same with -Ep .png" ||
		bad "small adaptive rays or -Eq differ with -Ep .png"
else
	echo "skip the .png pictures (no OpenImageIO module to write .png)"
fi

# The tall pictures' rows against the small ones': rows [0, 128) of the first repeat, then rows
# [128, 256) of the second for every other repeat; the quadtree's bottom border once, at the end,
# and the adaptive plan's last grid row (its row 128N, the small picture's 256).
cat > rows.py << 'EOF'
import sys
def rows(path):
    d = open(path, 'rb').read()
    parts, i = [], 0
    while len(parts) < 4:  # P5, the comment (the command line), size, maxval
        j = d.index(b'\n', i); parts.append(d[i:j]); i = j + 1
    w, h = map(int, parts[2].split())
    return [d[i + r * w:i + (r + 1) * w] for r in range(h)]
tall, small, n, mode = rows(sys.argv[1]), rows(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
want = small[:128] + small[128:256] * (n - 1)
if mode == 'quadtree':
    want = want[:-1] + [small[255]]  # the bottom border
    for k in range(n - 1): want[128 * k + 127] = small[127]  # inside the picture
else:
    want += [small[256]]
ones = sum(r.count(b'\xff') for r in tall)
print(ones if tall == want else 'differ: %d rows, want %d; first at %s' % (len(tall), len(want),
      next((i for i, (a, b) in enumerate(zip(tall, want)) if a != b), None)))
EOF
# Rays to a pipe, the pictures to files, under the limit.
check_tall() { # mode h small-prefix
	local mode=$1 h=$2 s=$3
	local rays
	rays=$(limited $h -Em $mode -Er - -Eq t${h}q.pgm -Ep t${h}p.pgm 2> tall.err | wc -l)
	local tq="" tp=""
	tq=$(python3 rows.py t${h}q.pgm ${s}q.pgm $N $mode 2>&1 | tail -n 1) &&
		tp=$(python3 rows.py t${h}p.pgm ${s}p.pgm $N $mode 2>&1 | tail -n 1)
	if [ "$rays" -gt 0 ] && [ "$tp" = "$rays" ] && [ -n "$tq" ] && [ "$tq" -eq "$tq" ] 2> /dev/null; then
		ok "$mode $W x $h: $rays rays and -Eq/-Ep written as planned under $limit KB, the small pictures' rows"
	else
		bad "$mode $W x $h: $rays rays ($(tail -n 1 tall.err)); -Eq: $tq; -Ep: $tp"
	fi
	rm -f t${h}q.pgm t${h}p.pgm
}
check_tall quadtree $H s256
check_tall adaptive $((H + 1)) a257
# The corners mode pictures what its frame traces, band by band as the rows are written: its grid
# rows every -Ex rows, the band's last shared with the next as the adaptive plan's.
sel 257 -Em corners -Eq c257q.pgm -Ep c257p.pgm > /dev/null || bad "small corners"
limited $((H + 1)) -Em corners -Eq t${H}q.pgm -Ep t${H}p.pgm > /dev/null 2> tall.err
rc=$? cq=$(python3 rows.py t${H}q.pgm c257q.pgm $N adaptive 2>&1 | tail -n 1)
cp=$(python3 rows.py t${H}p.pgm c257p.pgm $N adaptive 2>&1 | tail -n 1)
[ $rc -eq 0 ] && [ "$cp" -gt 0 ] 2> /dev/null && [ "$cq" -gt "$cp" ] 2> /dev/null &&
	ok "corners $W x $((H + 1)): -Eq/-Ep ($cp pixels traced) written as traced under $limit KB, the small pictures' rows" ||
	bad "corners $W x $((H + 1)): rc $rc ($(tail -n 1 tall.err)); -Eq: $cq; -Ep: $cp"
rm -f t${H}q.pgm t${H}p.pgm

# -Ec: the k-th colour (k mod S, S the samples of one repeat) lands where the small picture's k-th
# does, so the tall picture's scanlines are the small one's repeated.
S=$(($(wc -l < s256.rays) / 2))
awk -v n=$S 'BEGIN { for (k = 0; k < n; k++) printf "%d 0.5 1\n", k }' > c128.txt
awk -v n=$S -v N=$N 'BEGIN { for (k = 0; k < n * N; k++) printf "%d 0.5 1\n", k % n }' > c$H.txt
sel 128 -Ec c128.txt > small.hdr || bad "small -Ec"
limited $H -Ec c$H.txt > tall.hdr 2> tall.err
rc=$?
body small.hdr | sed 1d > small.data
for i in $(seq $N); do cat small.data; done > want.data
if [ $rc -eq 0 ] && [ "$(hval tall.hdr SAMPLED_PIXELS)" = $((S * N)) ] && body tall.hdr | sed 1d | cmp -s - want.data; then
	ok "-Ec $W x $H: $((S * N)) colours read as the picture is written under $limit KB, the small picture's scanlines"
else
	bad "-Ec $W x $H: rc $rc $(tail -n 1 tall.err), $(hval tall.hdr SAMPLED_PIXELS) samples, scanlines differ"
fi
# From standard input, a colour short: an error where it is met, and no -o picture left.
head -n -1 c$H.txt | limited $H -Ec - -o cut.hdr 2> cut.err
rc=$?
[ $rc -eq 1 ] && [ ! -e cut.hdr ] && grep -q "<stdin>:$((S * N)): the colours end after $((S * N - 1)) of the plan's $((S * N)) rays" cut.err &&
	ok "-Ec - a colour short: $(cat cut.err)" || bad "-Ec - short: rc $rc, $(cat cut.err)"
# The plan's pictures are written before the picture: two outputs on one name are refused first.
expect 1 "qsrpict: fatal - -Eq and -Ep both write \"same.pgm\": give each its own file" sel 128 -Eq same.pgm -Ep same.pgm
[ ! -e same.pgm ] || bad "same.pgm was written"
exit $fail
