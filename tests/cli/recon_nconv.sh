#!/bin/bash
# recon_nconv.sh: nconv end to end: file and pipe give the same picture, the header is kept and
# extended, outputs through OIIO, every method, and the bad inputs (not sparse, truncated, wrong
# G-buffer size, existing output): one-line error, exit 1, nothing overwritten.
set -u
BIN=${QSR_BIN:?} DATA=${QSR_DATA:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
REF=$DATA/reference/cornell/cornell_512_ab1_ps1.hdr

"$BIN/sparsify" -R 0.1 -seed 3 -o "$T/s.hdr" "$REF" || fail "sparsify"
grep -a -q "^SAMPLED_PIXELS= 26214$" "$T/s.hdr" || fail "sparsify: SAMPLED_PIXELS"

# From a file and from a pipe: the same pixels; the header keeps the input's lines, drops
# SAMPLED_PIXELS= (the output is a full picture) and ends with nconv's own command.
"$BIN/nconv" "$T/s.hdr" > "$T/a.hdr" || fail "nconv file"
"$BIN/nconv" < "$T/s.hdr" > "$T/b.hdr" || fail "nconv pipe"
head -c 2000 "$T/a.hdr" | grep -a -q "^rpict -vtv" || fail "input header not kept"
head -c 2000 "$T/a.hdr" | grep -a -q "^nconv $T/s.hdr$" || fail "own command missing"
head -c 2000 "$T/b.hdr" | grep -a -q "^nconv$" || fail "own command missing (pipe)"
head -c 2000 "$T/a.hdr" | grep -a -q "SAMPLED_PIXELS" && fail "SAMPLED_PIXELS kept in a full picture"
cmp <(tail -c 100000 "$T/a.hdr") <(tail -c 100000 "$T/b.hdr") || fail "file and pipe differ"
# A Radiance reader (OIIO's) agrees that it is a 512x512 picture.
iinfo "$T/a.hdr" | grep -q "512 x  512" || fail "iinfo cannot read the output"

# Every method runs; each is closer to the reference than the sparse picture itself (on the
# 128x128 Cornell box, to keep HDR-FLIP quick).
SMALL=$DATA/reference/cornell/cornell_128_ab1_converged.hdr
"$BIN/sparsify" -Q 0.1 -o "$T/q.hdr" "$SMALL" || fail "sparsify -Q"
oiiotool --pattern constant:color=5,0,0,1,1 128x128 5 --chnames Z,N.X,N.Y,N.Z,id -d float \
    -o "$T/g128.exr" || fail "oiiotool G-buffer"
for m in nc vnc ea pp; do
    "$BIN/nconv" -M $m -g "$T/g128.exr" "$T/q.hdr" > "$T/$m.hdr" 2>/dev/null || fail "nconv -M $m"
done
"$BIN/imgcmp" -j "$SMALL" "$T/q.hdr" "$T/nc.hdr" "$T/vnc.hdr" "$T/ea.hdr" "$T/pp.hdr" > "$T/m.json" ||
    fail "imgcmp"
python3 - "$T/m.json" <<'PY' || fail "reconstructions not better than the samples"
import json, sys
r = json.load(open(sys.argv[1]))["results"]
sparse = r[0]["flip_mean"]
for x in r[1:]:
    assert x["flip_mean"] < 0.8 * sparse, (x["test"], x["flip_mean"], sparse)
PY

# -M ea with an edge map alone (no G-buffer; a Radiance picture, read natively): an edge map of the picture's
# own edges (the reference's absolute Laplacian) keeps the sides of each edge apart, and the
# result is closer to the reference than plain NC.
oiiotool "$SMALL" --ch R,G,B --laplacian --abs -o "$T/lap.hdr" || fail "oiiotool edge map"
"$BIN/nconv" -M ea -e "$T/lap.hdr" "$T/q.hdr" > "$T/eae.hdr" || fail "nconv -M ea -e"
"$BIN/imgcmp" -j "$SMALL" "$T/nc.hdr" "$T/eae.hdr" > "$T/m2.json" || fail "imgcmp (edge map)"
python3 - "$T/m2.json" <<'PY' || fail "edge-map reconstruction not better than plain NC"
import json, sys
r = json.load(open(sys.argv[1]))["results"]
assert r[1]["flip_mean"] < r[0]["flip_mean"], (r[1]["flip_mean"], r[0]["flip_mean"])
PY

# -o through OIIO keeps the header in ImageDescription; RGBE and EXR agree.
"$BIN/nconv" -o "$T/a.exr" "$T/s.hdr" || fail "nconv -o exr"
iinfo -v "$T/a.exr" | grep -q 'ImageDescription: "#?RADIANCE' || fail "exr without header"
"$BIN/imgcmp" -nf -ny "$T/a.hdr" "$T/a.exr" | awk 'NR==4 { ok = $3 < 0.01 } END { exit !ok }' ||
    fail "exr differs from hdr"
oiiotool --pattern constant:color=5,0,0,1,1 512x512 5 --chnames Z,N.X,N.Y,N.Z,id -d float \
    -o "$T/g.exr" || fail "oiiotool G-buffer"
"$BIN/nconv" -o "$T/a.png" "$T/s.hdr" || fail "nconv -o png"
iinfo "$T/a.png" | grep -q "uint8 png" || fail "png not written"

expect_error() { # expected message, then the command (stdin from $IN)
    local want=$1
    shift
    local out rc
    out=$("$@" 2>&1 >"$T/out.hdr" <"$IN")
    rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, not 1, for: $*"
    [ "$out" = "$want" ] || fail "message \"$out\", not \"$want\""
}
IN=/dev/null
expect_error "nconv: fatal - $REF: not a sparse sample picture (no SAMPLED_PIXELS= line)" "$BIN/nconv" "$REF"
head -c 150000 "$T/s.hdr" > "$T/cut.hdr"
IN=$T/cut.hdr
expect_error "nconv: fatal - standard input: truncated picture: 219 of 512 scanlines" "$BIN/nconv"
IN=/dev/null
oiiotool --pattern constant:color=5,0,0,1,1 256x256 5 --chnames Z,N.X,N.Y,N.Z,id -d float -o "$T/g2.exr"
expect_error "nconv: fatal - $T/g2.exr: guide size 256x256 does not match the picture's 512x512" \
    "$BIN/nconv" -M ea -g "$T/g2.exr" "$T/s.hdr"
expect_error "nconv: fatal - -M ea needs a G-buffer (-g file.exr), an edge map (-e file) or both (usage: nconv [-M nc|vnc|ea|pp|dt|dt1][-G sigma][-C frac][-E dz dn da][-et t][-ew w][-ei n][-F][-L][-n threads][-g gbuffer.exr][-e edges][-o out.ext [-ow]][-t][-defaults] [sparse.hdr])" \
    "$BIN/nconv" -M ea "$T/s.hdr"
printf 'P2\n3 2\n255\n0 0 0 0 0 0\n' > "$T/e2.pgm"
expect_error "nconv: fatal - $T/e2.pgm: guide size 3x2 does not match the picture's 512x512" \
    "$BIN/nconv" -M ea -e "$T/e2.pgm" "$T/s.hdr"
expect_error "nconv: fatal - $T/e2.pgm: edge map size 3x2 does not match the G-buffer's 512x512" \
    "$BIN/nconv" -M ea -g "$T/g.exr" -e "$T/e2.pgm" "$T/s.hdr"
"$BIN/nconv" -e "$T/e2.pgm" "$T/s.hdr" 2>&1 >/dev/null | grep -q "^nconv: warning - -g and -e guide -M ea, dt and dt1 only: not read for -M nc$" ||
    fail "no warning for -e without -M ea"
expect_error "nconv: fatal - $T/g.exr: not a Radiance picture" "$BIN/nconv" "$T/g.exr"

# An existing -o file is never replaced without -ow, and is left untouched by a failed run.
echo keep > "$T/exists.hdr"
expect_error "nconv: fatal - $T/exists.hdr: output exists (use -ow to replace it)" \
    "$BIN/nconv" -o "$T/exists.hdr" "$T/s.hdr"
expect_error "nconv: fatal - $REF: not a sparse sample picture (no SAMPLED_PIXELS= line)" \
    "$BIN/nconv" -ow -o "$T/exists.hdr" "$REF"
[ "$(cat "$T/exists.hdr")" = keep ] || fail "existing output changed"
"$BIN/nconv" -ow -o "$T/exists.hdr" "$T/s.hdr" || fail "-ow"
cmp <(tail -c 100000 "$T/exists.hdr") <(tail -c 100000 "$T/a.hdr") || fail "-ow output differs"
ls "$T" | grep -q tmp && fail "temporary file left behind"

"$BIN/nconv" -defaults | grep -q "^-M nc " || fail "-defaults"
# -defaults prints what the options set (the same table parses them), and -n 0 is every core.
d=$("$BIN/nconv" -M vnc -G 1.5 -F+ -L -n 0 -defaults)
echo "$d" | grep -q "^-G 1.5 " && echo "$d" | grep -q "^-C 0.1 " && echo "$d" | grep -q "^-F+ " &&
	echo "$d" | grep -q "^-L+ " && echo "$d" | grep -q "^-n 0 " || fail "-defaults after options: $d"
expect_error 'nconv: fatal - bad number "-1" for option -G' "$BIN/nconv" -G -1
echo "recon_nconv: ok"
