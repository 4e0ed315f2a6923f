#!/bin/bash
# patches_rtrace.sh: a selective render traced by an rtrace: qsrpict -Er | qsrtrace | qsrpict -Ec
# gives exactly the pixels of qsrpict -E (Cornell box, transparent scene, every mode); qsrtrace
# against known values, its formats, threads and interactive use; patches/rtrace-selective.sh with
# qsrtrace and with a stand-in for stock rtrace and oconv; and the errors of both ends.
set -u
bin=${QSR_BIN:?}; data=${QSR_DATA:?}; src=${QSR_SRC:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
q="$bin/qsrpict"; t="$bin/qsrtrace"
body() { sed '1,/^$/d' "$1"; }
hval() { sed '/^$/q' "$1" | sed -n "s/^$2= *//p" | tail -n 1; }
# Values equal within a relative tolerance, line by line and column by column.
close() { awk -v tol="$3" 'NR == FNR { for (i = 1; i <= NF; ++i) a[FNR, i] = $i; na = FNR; next }
	{ for (i = 1; i <= NF; ++i) { d = a[FNR, i] - $i; if (d < 0) d = -d; m = $i < 0 ? -$i : $i
	  if (d > tol * m + 1e-30) bad++ } ; nb = FNR } END { exit !(bad == 0 && na == nb && na > 0) }' "$1" "$2"; }
cp "$data/reference/cornell/cornell.rad" "$data/reference/cornell/cornell.vf" \
	"$data/reference/transparent.rad" "$data/reference/transparent.vf" .
# rpict's defaults where rtrace's differ: qsrtrace then renders as qsrpict does.
R="-dt 0.05 -dc 0.5 -ds 0.25 -dr 1 -aa 0.2 -ar 64 -ad 512 -as 128 -lr 7 -u-"
S=128

# --- the guides: snapshot's edge maps, or a drawn one where snapshot is not built
for s in cornell transparent; do
	if [ -x "$bin/snapshot" ]; then
		"$bin/snapshot" -vf $s.vf -x $S -y $S -w- -E $s.pgm $s.rad 2> snap.err || bad "snapshot $s: $(cat snap.err)"
	else
		awk -v n=$S 'BEGIN { print "P2"; print n, n; print 255; for (r = 0; r < n; ++r) { l = ""
			for (x = 0; x < n; ++x) { d = sqrt((x - 60) ^ 2 + (r - 70) ^ 2); l = l " " ((x == r || (d > 30 && d < 32)) ? 255 : 0) }
			print l } }' > $s.pgm
	fi
done

# --- the pipeline gives the pixels of a normal selective run, byte for byte
for s in cornell transparent; do
	V="-vf $s.vf -x $S -y $S -w- -ab 0 -pj 0"
	for m in quadtree adaptive full; do
		"$q" $V -Em $m -E $s.pgm $s.rad > normal_$m.hdr
		"$q" $V -Em $m -E $s.pgm -Er - $s.rad > rays_$m.txt
		"$t" -h -w- $R -ab 0 $s.rad < rays_$m.txt > colours_$m.txt
		"$q" $V -Em $m -E $s.pgm -Ec - $s.rad < colours_$m.txt > piped_$m.hdr
		n=$(hval normal_$m.hdr SAMPLED_PIXELS); [ -n "$n" ] || n=$(hval normal_$m.hdr TRACED_PIXELS)
		[ -s normal_$m.hdr ] && [ "$(wc -l < rays_$m.txt)" = "$n" ] && [ "$(wc -l < colours_$m.txt)" = "$n" ] \
			&& cmp -s <(body normal_$m.hdr) <(body piped_$m.hdr) \
			&& ok "$s $m: qsrpict -Er | qsrtrace | qsrpict -Ec = qsrpict -E, $n rays, byte for byte" \
			|| bad "$s $m: the piped picture differs ($n samples, $(wc -l < rays_$m.txt) rays)"
	done
	# The header is a selective run's: same lines but the command (and the times).
	diff <(sed '/^$/q' normal_quadtree.hdr | grep -v '^qsrpict \|^CAPDATE=\|^GMT=\|^RENDER_STATS=') \
		<(sed '/^$/q' piped_quadtree.hdr | grep -v '^qsrpict \|^CAPDATE=\|^GMT=\|^RENDER_STATS=') > /dev/null \
		&& sed '/^$/q' piped_quadtree.hdr | grep -q "^qsrpict .* -Ec -" && ok "$s: the header of a selective run" \
		|| bad "$s: header differs: $(diff <(sed '/^$/q' normal_quadtree.hdr) <(sed '/^$/q' piped_quadtree.hdr))"
done
# Through real pipes, with threads, and the patch script (qsrtrace found on PATH).
V="-vf cornell.vf -x $S -y $S -w- -ab 0 -pj 0"
"$q" $V -E cornell.pgm -Er - | "$t" -h -n 3 -w- $R cornell.rad | "$q" $V -E cornell.pgm -Ec - > pipe3.hdr
"$q" $V -E cornell.pgm cornell.rad > normal.hdr
cmp -s <(body normal.hdr) <(body pipe3.hdr) && ok "through pipes, qsrtrace -n 3" || bad "pipes with -n 3 differ"
PATH="$bin:$PATH" RTRACE=qsrtrace "$src/patches/rtrace-selective.sh" $V -E cornell.pgm cornell.rad > script.hdr 2> script.err
cmp -s <(body normal.hdr) <(body script.hdr) && ok "patches/rtrace-selective.sh with RTRACE=qsrtrace" || bad "script: $(cat script.err)"
PATH="$bin:$PATH" RTRACE=qsrtrace "$src/patches/rtrace-selective.sh" $V -E cornell.pgm -o script_o.hdr cornell.rad 2> script.err
cmp -s <(body normal.hdr) <(body script_o.hdr) && ok "the script with -o" || bad "script -o: $(cat script.err)"
# A stand-in for stock Radiance: an rtrace that takes stock's options only and an octree (here a
# file naming the scene files, made by a stand-in oconv), so the script's stock path runs.
mkdir fake
cat > fake/oconv << 'EOF'
#!/bin/bash
for f in "$@"; do [ -f "$f" ] || { echo "oconv: cannot open $f" >&2; exit 1; }; echo "$PWD/$f"; done
EOF
cat > fake/rtrace << EOF
#!/bin/bash
args=("\$@"); oct=\${args[-1]}; unset 'args[-1]'
for a in "\${args[@]}"; do case \$a in -h|-fa|-ov|-ld+|-u-|-w-|-d?|-a?|-l?|-n|[0-9.]*) ;; *) echo "rtrace: bad option \$a" >&2; exit 1 ;; esac; done
echo "\${args[*]}" > "$tmp/rtrace.args"
exec "$t" -w- "\${args[@]}" \$(cat "\$oct")
EOF
chmod +x fake/oconv fake/rtrace
PATH="$tmp/fake:$bin:$PATH" "$src/patches/rtrace-selective.sh" $V -E cornell.pgm cornell.rad > stock.hdr 2> stock.err
cmp -s <(body normal.hdr) <(body stock.hdr) && grep -q -- "^-h -fa -ov $R -w- -ab 0\$" rtrace.args \
	&& ok "the script with a stock rtrace and oconv (stand-ins): -h -fa -ov, rpict's defaults, the user's options" \
	|| bad "stock path: $(cat stock.err) $(cat rtrace.args 2> /dev/null)"
# Aft clipping: the rays' lengths are the limits (vwrays' convention); the script adds -ld.
Va="-vf cornell.vf -va 1000 -x 64 -y 64 -w- -ab 0 -pj 0"
awk 'BEGIN { print "P2"; print 64, 64; print 255; for (i = 0; i < 4096; ++i) print (i % 7 == 0) ? 255 : 0 }' > g64.pgm
"$q" $Va -E g64.pgm cornell.rad > aft.hdr
PATH="$bin:$PATH" RTRACE=qsrtrace "$src/patches/rtrace-selective.sh" $Va -E g64.pgm cornell.rad > aft_s.hdr 2> aft.err
"$q" $Va -E g64.pgm -Er - | head -n 1 | awk '{ exit !(sqrt($4 * $4 + $5 * $5 + $6 * $6) > 999) }' \
	&& cmp -s <(body aft.hdr) <(body aft_s.hdr) && ok "aft clipping: direction lengths are the limits, rtrace -ld" || bad "aft clipping: $(cat aft.err)"
# Outside a fisheye: zero rays (as vwrays), zero values back.
Vh="-vf cornell.vf -vth -vh 180 -vv 180 -x 64 -y 64 -w- -ab 0 -pj 0"
"$q" $Vh -E g64.pgm -Em full -Er - > fish.txt
zeros=$(grep -c '^0 0 0 0 0 0$' fish.txt)
"$t" -h -w- $R cornell.rad < fish.txt | "$q" $Vh -E g64.pgm -Em full -Ec - > fish.hdr
"$q" $Vh -E g64.pgm -Em full cornell.rad > fish_n.hdr
[ "$zeros" -gt 500 ] && cmp -s <(body fish.hdr) <(body fish_n.hdr) && ok "fisheye: $zeros rays outside are zero rays, black pixels" || bad "fisheye: $zeros zero rays"

# --- qsrtrace against known values
# A light seen directly (facing the origin), and apart from it a plastic lit by -av alone.
printf 'void light lamp 0 0 3 10 20 30\nlamp polygon panel 0 0 12 -1 -1 5 -1 1 5 1 1 5 1 -1 5\n' > known.rad
printf 'void plastic grey 0 0 5 .5 .4 .3 0 0\ngrey polygon floor 0 0 12 -1 -1 -1 1 -1 -1 1 1 -1 -1 1 -1\n' > amb.rad
printf '0 0 0 0 0 1\n0 0 0 1 0 0\n0 0 0 0 0 0\n0 0 0 0 0 2.5\n' | "$t" -h known.rad > known.txt
printf '0 0 0 0 0 -1\n0 0 0 0 0 1\n' | "$t" -h -av 1 1 1 amb.rad >> known.txt
printf '10 20 30\n0 0 0\n0 0 0\n10 20 30\n.5 .4 .3\n0 0 0\n' > known.want
close known.want known.txt 1e-7 && ok "known values: a light 10 20 30, a miss, a zero direction, an unnormalised direction, plastic .5 .4 .3 under -av 1" \
	|| bad "known values: $(cat known.txt)"
"$t" -h -ld known.rad <<< '0 0 0 0 0 4.9' > ld.txt; "$t" -h -ld known.rad <<< '0 0 0 0 0 5.1' >> ld.txt
printf '0 0 0\n10 20 30\n' | close - ld.txt 1e-7 && ok "-ld: a direction's length limits the ray" || bad "-ld: $(cat ld.txt)"
# A lit point of the Cornell box: the centre pixel of a 3x3 qsrpict -ps 1 -pj 0 picture is the
# view direction's ray (flat scanlines: the last 36 bytes are the 9 pixels).
"$q" -vf cornell.vf -x 3 -y 3 -ps 1 -pj 0 -w- cornell.rad > c3.hdr
tail -c 36 c3.hdr | od -An -tu1 -v -w4 | sed -n 5p | awk '{ f = 2 ^ ($4 - 136); printf "%.9g %.9g %.9g\n", ($1 + .5) * f, ($2 + .5) * f, ($3 + .5) * f }' > c3.want
echo "278 273 -800 0 0 1" | "$t" -h -w- $R cornell.rad > c3.txt
close c3.want c3.txt 0.01 && awk '{ exit !($1 > 0.05) }' c3.txt && ok "a lit point: qsrtrace = qsrpict's pixel ($(cat c3.txt | tr '\t' ' '))" \
	|| bad "lit point: qsrtrace $(cat c3.txt), qsrpict $(cat c3.want)"
# rtrace's defaults where they differ from rpict's.
"$t" -defaults > def.txt
grep -q '^-ds 0.200000' def.txt && grep -q '^-dt 0.030000' def.txt && grep -q '^-dc 0.750000' def.txt && grep -q '^-dr 2 ' def.txt \
	&& grep -q '^-aa 0.100000' def.txt && grep -q '^-ar 256 ' def.txt && grep -q '^-ad 1024 ' def.txt && grep -q '^-as 512 ' def.txt \
	&& grep -q '^-lr -10 ' def.txt && grep -q '^-u+' def.txt && grep -q '^-h+' def.txt && grep -q '^-faa' def.txt \
	&& ! grep -q '^-v\|^-x\|^-p' def.txt && ok "-defaults: rtrace's defaults" || bad "-defaults: $(cat def.txt)"

# --- formats: header, binary input and output, round trips
rays=rays_quadtree.txt # the transparent scene's rays, from above
head -n 300 $rays > r300.txt
"$t" -h -w- transparent.rad < r300.txt > fa.txt
"$t" -w- transparent.rad < r300.txt > fa_h.txt
[ "$(head -n 1 fa_h.txt)" = '#?RADIANCE' ] && sed '/^$/q' fa_h.txt | grep -q '^FORMAT=ascii$' && cmp -s fa.txt <(body fa_h.txt) \
	&& ok "header: #?RADIANCE, FORMAT=ascii, then the values; -h leaves it out" || bad "header: $(head -n 6 fa_h.txt)"
perl -ne 'print pack("d6", split)' r300.txt > r300.d
perl -ne 'print pack("f6", split)' r300.txt > r300.f
"$t" -h -w- -fda transparent.rad < r300.d > fda.txt
cmp -s fa.txt fda.txt && ok "-fda: double input = ASCII input exactly" || bad "-fda differs from -fa"
"$t" -h -w- -faf transparent.rad < r300.txt > faf.bin
"$t" -h -w- -fad transparent.rad < r300.txt > fad.bin
[ "$(wc -c < faf.bin)" = 3600 ] && cmp -s fa.txt <(perl -e 'local $/ = \12; while (<STDIN>) { printf "%.8e\t%.8e\t%.8e\t\n", unpack("f3", $_) }' < faf.bin) \
	&& ok "-faf: the floats the ASCII values spell" || bad "-faf: $(wc -c < faf.bin) bytes"
perl -e 'local $/ = \24; while (<STDIN>) { printf "%.17g %.17g %.17g\n", unpack("d3", $_) }' < fad.bin > fad.txt
[ "$(wc -c < fad.bin)" = 7200 ] && close fa.txt fad.txt 1e-7 && ok "-fad: doubles within float rounding of the ASCII values" || bad "-fad"
"$t" -h -w- -fff transparent.rad < r300.f > fff.bin
perl -e 'local $/ = \12; while (<STDIN>) { printf "%.8e\n", unpack("f3", $_) }' < fff.bin > fff.txt
[ "$(wc -c < fff.bin)" = 3600 ] && close <(cut -f1 fa.txt) fff.txt 1e-3 && ok "-fff: float rays in, floats out" || bad "-fff"
"$t" -w- -fdd transparent.rad < r300.d > fdd_h.bin
sed '/^$/q' fdd_h.bin | grep -q '^FORMAT=double$' && sed '/^$/q' fdd_h.bin | grep -q '^BigEndian=0$' \
	&& [ "$(body fdd_h.bin | wc -c)" = 7200 ] && ok "-fdd header: FORMAT=double, BigEndian=0" || bad "-fdd header"
# An input with a header (a tool that writes one) is read past it.
{ printf '#?RADIANCE\nvwrays\nFORMAT=ascii\n\n'; cat r300.txt; } | "$t" -h -w- transparent.rad > fa_in.txt
cmp -s fa.txt fa_in.txt && ok "a header on the rays is passed over" || bad "input header"

# --- threads, random streams, interactive use
cat > jit.rad << 'EOF'
void light lamp 0 0 3 100 100 100
lamp polygon panel 0 0 12 -1 -1 3 -1 1 3 1 1 3 1 -1 3
void plastic grey 0 0 5 .5 .5 .5 0 0
grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0
void plastic post 0 0 5 .5 .5 .5 0 0
post cylinder pole 0 0 7 .3 .3 0 .3 .3 2.5 .2
EOF
awk 'BEGIN { for (i = 0; i < 3000; ++i) printf "%g %g 2.9 0 0 -1\n", (i % 60) / 10 - 3, int(i / 60) / 10 - 2.5 }' > jrays.txt
for n in 1 2 5; do "$t" -h -w- -dj 0.9 -ds 0.05 -n $n jit.rad < jrays.txt > j$n.txt; done
"$t" -h -w- -dj 0.9 -ds 0.05 -n 5 jit.rad < jrays.txt > j5b.txt
[ -s j1.txt ] && cmp -s j1.txt j2.txt && cmp -s j1.txt j5.txt && cmp -s j1.txt j5b.txt && [ "$(sort -u j1.txt | wc -l)" -gt 100 ] \
	&& ok "-dj 0.9 (random source samples): the same values for -n 1/2/5 and run to run" || bad "threads change the values"
"$t" -h -w- -dj 0.9 -ds 0.05 -u- jit.rad < jrays.txt > ju.txt
tac jrays.txt | "$t" -h -w- -dj 0.9 -ds 0.05 -u- jit.rad | tac > jur.txt
cmp -s ju.txt jur.txt && ! cmp -s ju.txt j1.txt && ok "-u-: a ray's value depends on the ray alone; -u+ on its place" || bad "-u- streams"
# One ray at a time: the value comes back before the input ends.
coproc QT { "$t" -h -w- cornell.rad; }
qt_pid=$QT_PID # bash unsets QT_PID as soon as the coprocess ends
echo "278 273 -800 0 0 1" >&"${QT[1]}"
if read -r -t 10 v1 v2 v3 <&"${QT[0]}" && awk -v v="$v1" 'BEGIN { exit !(v > 0.05) }'; then
	ok "interactive: a value back for each ray as it comes ($v1)"
else
	bad "interactive: no value back"
fi
qfd=${QT[1]}; exec {qfd}>&-
wait "$qt_pid" 2> /dev/null

# --- errors: one line, file and line, exit 1, nothing written
V="-vf cornell.vf -x $S -y $S -w- -ab 0 -pj 0"
err() { # err NAME WANT-RC WANT-MESSAGE-REGEX: checks rc, a single stderr line matching
	local rc=$1 want=$2 re=$3 name=$4
	if [ "$rc" -eq "$want" ] && [ "$(wc -l < e.txt)" -eq 1 ] && grep -Eq -- "$re" e.txt; then ok "$name: $(cat e.txt)"; else bad "$name: rc $rc, $(cat e.txt)"; fi
}
"$q" $V -E cornell.pgm -Er cr.txt cornell.rad; "$t" -h -w- $R cornell.rad < cr.txt > cc.txt; n=$(wc -l < cc.txt)
head -n $((n - 5)) cc.txt | "$q" $V -E cornell.pgm -Ec - -o short.hdr cornell.rad 2> e.txt
err $? 1 "^qsrpict: fatal - <stdin>:$((n - 4)): the colours end after $((n - 5)) of the plan's $n rays" "a short colour stream"
[ ! -e short.hdr ] && ok "no picture made" || bad "short.hdr was made"
{ cat cc.txt; echo "1 2 3"; } > long.txt
"$q" $V -E cornell.pgm -Ec long.txt cornell.rad > long.hdr 2> e.txt
err $? 1 "^qsrpict: fatal - long.txt:$((n + 1)): more colours than the plan's $n rays$" "a long colour stream"
[ ! -s long.hdr ] && ok "nothing on stdout" || bad "long.hdr has $(wc -c < long.hdr) bytes"
sed '17s/.*/0.1 abc 0.3/' cc.txt > nan.txt
echo keep > kept.hdr
"$q" $V -E cornell.pgm -Ec nan.txt -o fresh.hdr cornell.rad 2> e.txt
err $? 1 '^qsrpict: fatal - nan.txt:17: bad colour value "abc"' "a non-numeric colour"
[ ! -e fresh.hdr ] && ok "no -o file made" || bad "fresh.hdr made"
"$q" $V -E cornell.pgm -Ec cc.txt -o kept.hdr cornell.rad 2> e.txt
err $? 1 'output file "kept.hdr" exists' "-Ec -o an existing file"
[ "$(cat kept.hdr)" = keep ] && ok "the existing file is untouched" || bad "kept.hdr was changed"
sed '5s/$/ 0.5/' cc.txt > four.txt
"$q" $V -E cornell.pgm -Ec four.txt cornell.rad > /dev/null 2> e.txt
err $? 1 '^qsrpict: fatal - four.txt:5: 4 values where a colour "r g b" was expected' "four values on a line"
{ printf '#?RADIANCE\nrtrace\nFORMAT=ascii\n\n'; cat cc.txt; } | "$q" $V -E cornell.pgm -Ec - cornell.rad > hdr_in.hdr 2> e.txt
cmp -s <(body normal.hdr) <(body hdr_in.hdr) && ok "-Ec reads past rtrace's header (no -h)" || bad "-Ec with a header: $(cat e.txt)"
{ printf '#?RADIANCE\nrtrace\nFORMAT=float\n\n'; } | "$q" $V -E cornell.pgm -Ec - cornell.rad > /dev/null 2> e.txt
err $? 1 '^qsrpict: fatal - <stdin>:3: the colours are FORMAT=float' "-Ec with binary colours"
"$q" $V -E cornell.pgm -Er cr.txt cornell.rad 2> e.txt
err $? 1 'output file "cr.txt" exists' "-Er to an existing file"
"$q" $V -Er - cornell.rad 2> e.txt > /dev/null
err $? 1 'need a guide' "-Er without a guide"
"$q" $V -E cornell.pgm -Er - -o x.hdr cornell.rad 2> e.txt > /dev/null
err $? 1 '-Er writes rays, not a picture' "-Er with -o"
"$q" $V -E cornell.pgm -Er - -Ec cc.txt cornell.rad 2> e.txt > /dev/null
err $? 1 'give one of them' "-Er with -Ec"
printf '0 0 0 0 0 1\n0 0 0 0 x 1\n' | "$t" -h known.rad 2> e.txt > /dev/null
err $? 1 '^qsrtrace: fatal - <stdin>:2: bad number "x" in ray input' "qsrtrace: a non-numeric ray"
printf '0 0 0 0 0 1\n0 0 0\n' | "$t" -h known.rad 2> e.txt > /dev/null
err $? 1 '^qsrtrace: fatal - <stdin>:3: incomplete ray \(3 of 6 numbers' "qsrtrace: an incomplete ray"
head -c 40 r300.d | "$t" -h -fda known.rad 2> e.txt > /dev/null
err $? 1 '^qsrtrace: fatal - <stdin>: incomplete ray 1 at the end \(40 of 48 bytes\)' "qsrtrace: a short binary ray"
"$t" -h -od known.rad < /dev/null 2> e.txt
err $? 1 "^qsrtrace: fatal - output 'd' \(in -od\) is not supported yet" "qsrtrace -od"
"$t" -h -ovd known.rad < /dev/null 2> e.txt
err $? 1 "not supported yet" "qsrtrace -ovd"
"$t" -h -fac known.rad < /dev/null 2> e.txt
err $? 1 "output format 'c'.*not supported yet" "qsrtrace -fac"
"$t" -h -x 10 known.rad < /dev/null 2> e.txt
err $? 1 "option -x .*not supported yet" "qsrtrace -x"
"$t" -h < /dev/null 2> e.txt
err $? 1 "no scene file given" "qsrtrace without a scene"
printf '#?RADIANCE\nFORMAT=Radiance_octree\n\n' > s.oct
"$t" -h s.oct < /dev/null 2> e.txt
err $? 1 "s.oct: truncated octree" "qsrtrace with a truncated octree"
PATH="$bin:$PATH" RTRACE=qsrtrace "$src/patches/rtrace-selective.sh" $V -E cornell.pgm -bogus cornell.rad > /dev/null 2> e.txt; rc=$?
[ $rc -eq 1 ] && grep -q "command line error at '-bogus'" e.txt && ok "script: qsrpict's error, exit 1" || bad "script error: rc $rc $(cat e.txt)"
PATH="$bin:$PATH" RTRACE=no-such-rtrace "$src/patches/rtrace-selective.sh" $V -E cornell.pgm cornell.rad > /dev/null 2> e.txt
err $? 1 "no-such-rtrace not found" "script: no rtrace"
exit $fail
