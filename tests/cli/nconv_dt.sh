#!/bin/bash
# nconv_dt.sh: nconv -M dt (normalized convolution with the domain transform's recursive filter)
# and -M dt1 (the same weights fitting a plane) end to end on a quadtree-sampled Cornell box:
# they run with an edge map and with a G-buffer, write no NaN and the same bytes on any thread
# count, are closer to the full picture than the paper's -M nc on the same samples (FLIP and
# RMSE), and bad option values give one line and exit 1.
set -u
BIN=${QSR_BIN:?} DATA=${QSR_DATA:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
REF=$DATA/reference/cornell/cornell_512_ab1_ps1.hdr

# 10% of the pixels from a quadtree over the picture's own edges, and an edge map of the same
# edges (the absolute Laplacian: large on both sides of each edge).
"$BIN/sparsify" -Q 0.1 -o "$T/q.hdr" "$REF" || fail "sparsify"
oiiotool "$REF" --ch R,G,B --laplacian --abs -o "$T/lap.hdr" || fail "oiiotool edge map"

"$BIN/nconv" -M nc -o "$T/nc.hdr" "$T/q.hdr" || fail "nconv -M nc"
"$BIN/nconv" -M dt -e "$T/lap.hdr" -t -o "$T/dt.hdr" "$T/q.hdr" 2> "$T/dt.err" || fail "nconv -M dt"
grep -q "^nconv: dt, [0-9]* samples of 512x512, sigma " "$T/dt.err" || fail "-t report: $(cat "$T/dt.err")"
grep -q "warning" "$T/dt.err" && fail "warning from -M dt: $(cat "$T/dt.err")"
# Deterministic: one thread and three give the same picture.
"$BIN/nconv" -M dt -e "$T/lap.hdr" -n 1 "$T/q.hdr" > "$T/dt1.hdr" || fail "nconv -M dt -n 1"
"$BIN/nconv" -M dt -e "$T/lap.hdr" -n 3 "$T/q.hdr" > "$T/dt3.hdr" || fail "nconv -M dt -n 3"
cmp <(tail -c 300000 "$T/dt1.hdr") <(tail -c 300000 "$T/dt3.hdr") || fail "thread counts differ"
# A G-buffer of one surface with an object (other id) in the middle guides it too.
oiiotool --pattern constant:color=5,0,0,1,2 120x120 5 --chnames Z,N.X,N.Y,N.Z,id -d float \
    --pattern constant:color=5,0,0,1,1 512x512 5 --chnames Z,N.X,N.Y,N.Z,id -d float \
    --paste +200+200 -o "$T/g.exr" || fail "oiiotool G-buffer"
"$BIN/nconv" -M dt -g "$T/g.exr" -e "$T/lap.hdr" -o "$T/dtg.hdr" "$T/q.hdr" || fail "nconv -M dt -g"
"$BIN/nconv" -M dt1 -e "$T/lap.hdr" -n 1 -o "$T/dt1a.hdr" "$T/q.hdr" || fail "nconv -M dt1"
"$BIN/nconv" -M dt1 -e "$T/lap.hdr" -n 2 -o "$T/dt1b.hdr" "$T/q.hdr" || fail "nconv -M dt1 -n 2"
cmp <(tail -c 300000 "$T/dt1a.hdr") <(tail -c 300000 "$T/dt1b.hdr") || fail "dt1: thread counts differ"

# No NaN or infinity (imgcmp refuses such a picture without -if), and -M dt is closer to the
# full picture than -M nc on both the perceptual and the plain error.
"$BIN/imgcmp" -j -ny "$REF" "$T/nc.hdr" "$T/dt.hdr" "$T/dtg.hdr" "$T/dt1a.hdr" > "$T/m.json" 2> "$T/m.err" ||
    fail "imgcmp: $(cat "$T/m.err")"
grep -q -i "nan\|infinite" "$T/m.err" && fail "non-finite values: $(cat "$T/m.err")"
python3 - "$T/m.json" <<'PY' || fail "-M dt not better than -M nc"
import json, sys
nc, dt, dtg, dt1 = json.load(open(sys.argv[1]))["results"]
print("nc FLIP %.4f RMSE %.4f, dt FLIP %.4f RMSE %.4f, dt -g FLIP %.4f, dt1 FLIP %.4f RMSE %.4f" % (
    nc["flip_mean"], nc["rmse"], dt["flip_mean"], dt["rmse"], dtg["flip_mean"], dt1["flip_mean"],
    dt1["rmse"]), file=sys.stderr)
assert dt["flip_mean"] < 0.8 * nc["flip_mean"], (dt["flip_mean"], nc["flip_mean"])
assert dt["rmse"] < nc["rmse"], (dt["rmse"], nc["rmse"])
assert dtg["flip_mean"] < nc["flip_mean"], (dtg["flip_mean"], nc["flip_mean"])
assert dt1["flip_mean"] < 0.8 * nc["flip_mean"], (dt1["flip_mean"], nc["flip_mean"])
assert dt1["rmse"] < nc["rmse"], (dt1["rmse"], nc["rmse"])
PY

expect_error() { # expected message, then the command
    local want=$1
    shift
    local out rc
    out=$("$@" 2>&1 >"$T/out.hdr")
    rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, not 1, for: $*"
    [ "$out" = "$want" ] || fail "message \"$out\", not \"$want\""
}
expect_error 'nconv: fatal - bad integer "0" for option -ei' \
    "$BIN/nconv" -M dt -e "$T/lap.hdr" -ei 0 "$T/q.hdr"
expect_error 'nconv: fatal - bad integer "two" for option -ei' \
    "$BIN/nconv" -M dt -e "$T/lap.hdr" -ei two "$T/q.hdr"
expect_error 'nconv: fatal - bad number "-3" for option -ew' \
    "$BIN/nconv" -M dt -e "$T/lap.hdr" -ew -3 "$T/q.hdr"
expect_error 'nconv: fatal - bad number "inf" for option -G' \
    "$BIN/nconv" -M dt -e "$T/lap.hdr" -G inf "$T/q.hdr"
expect_error 'nconv: fatal - missing value for option -et' "$BIN/nconv" -M dt -e "$T/lap.hdr" -et
out=$("$BIN/nconv" -M dt "$T/q.hdr" 2>&1 >/dev/null)
[ $? -eq 1 ] && [ "$(echo "$out" | wc -l)" -eq 1 ] &&
    echo "$out" | grep -q "^nconv: fatal - -M dt needs a G-buffer (-g file.exr), an edge map (-e file) or both (usage: " ||
    fail "-M dt without a guide: $out"
expect_error 'nconv: fatal - unknown method "dt2" (nc, vnc, ea, pp, dt or dt1)' \
    "$BIN/nconv" -M dt2 -e "$T/lap.hdr" "$T/q.hdr"
[ -e "$T/out.hdr" ] && [ -s "$T/out.hdr" ] && fail "output written by a failed run"
echo "nconv_dt: ok"
