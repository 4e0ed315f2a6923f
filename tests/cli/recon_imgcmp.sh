#!/bin/bash
# recon_imgcmp.sh: imgcmp on the shared metric vectors (table and JSON), the error map, and the
# batch habit: a bad test file is reported, the others still compared, exit 1 at the end.
set -u
BIN=${QSR_BIN:?} DATA=${QSR_DATA:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
M=$DATA/metrics

"$BIN/imgcmp" "$M/ref.png" "$M/test.png" "$M/blur.png" > "$T/table.txt" || fail "imgcmp table"
# FLIP means of the authors' tool and idiff -p's failures (tests/data/metrics/README.md).
awk -v f="$M/test.png" '$1 == f { ok = $6 == "0.019569" && $8 == 975 } END { exit !ok }' "$T/table.txt" ||
    fail "test.png row: $(grep test.png "$T/table.txt")"
awk -v f="$M/blur.png" '$1 == f { ok = $6 == "0.023733" && $8 == 4779 } END { exit !ok }' "$T/table.txt" ||
    fail "blur.png row: $(grep blur.png "$T/table.txt")"
grep -q "Table 2" "$T/table.txt" || fail "no Table 2 note"

"$BIN/imgcmp" -j -E "$T/map.exr" "$M/ref.png" "$M/test.png" > "$T/m.json" || fail "imgcmp -j"
python3 - "$T/m.json" <<'PY' || fail "JSON"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["hdr"] is False and abs(d["ppd"] - 67.02) < 0.01
r = d["results"][0]
assert abs(r["flip_mean"] - 0.019569) < 1e-5 and r["yee_failed_pixels"] == 975
for k in ("rmse", "rel_rmse", "psnr", "ssim", "flip_share_above", "yee_failed_share"):
    assert isinstance(r[k], float), k
PY
iinfo "$T/map.exr" | grep -q "512 x  512, 1 channel" || fail "error map"

# -nf -ny skip FLIP and Yee: "-" in the table, null in JSON.
"$BIN/imgcmp" -nf -ny "$M/ref.png" "$M/test.png" | awk 'NR==4 { ok = $6 == "-" && $9 == "-" } END { exit !ok }' ||
    fail "-nf -ny table"
"$BIN/imgcmp" -j -nf -ny "$M/ref.png" "$M/test.png" | grep -q '"flip_mean": null,.*"yee_failed_pixels": null' ||
    fail "-nf -ny JSON"
# Identical pictures: PSNR is printed as inf (null in JSON), the rest ideal.
"$BIN/imgcmp" -j "$M/ref.png" "$M/ref.png" | grep -q '"psnr": null, "ssim": 1,' || fail "identical"

# A missing test is reported by name, the next one still compared, exit 1.
out=$("$BIN/imgcmp" "$M/ref.png" "$T/none.png" "$M/test.png" 2>"$T/err.txt")
rc=$?
[ $rc -eq 1 ] || fail "exit $rc for a missing test"
grep -q "^imgcmp: $T/none.png: cannot open: No such file or directory$" "$T/err.txt" ||
    fail "message: $(cat "$T/err.txt")"
echo "$out" | grep -q "0.019569" || fail "the good test was not compared"
# Size mismatch, and an unreadable reference: fatal.
oiiotool "$M/ref.png" --resize 256x256 -o "$T/small.png"
"$BIN/imgcmp" "$M/ref.png" "$T/small.png" 2>&1 >/dev/null |
    grep -q "^imgcmp: $T/small.png: size 256x256 does not match the reference's 512x512$" || fail "size"
msg=$("$BIN/imgcmp" "$T/none.png" "$M/test.png" 2>&1)
[ $? -eq 2 ] || fail "missing reference: exit code"
[ "$msg" = "imgcmp: fatal - $T/none.png: cannot open: No such file or directory" ] || fail "ref: $msg"
# Bad options: one line, exit 1, the usage text made from the option table.
msg=$("$BIN/imgcmp" -ppd 0 "$M/ref.png" "$M/test.png" 2>&1)
[ $? -eq 1 ] && [ "$msg" = 'imgcmp: fatal - bad number "0" for option -ppd' ] || fail "-ppd 0: $msg"
msg=$("$BIN/imgcmp" -q "$M/ref.png" "$M/test.png" 2>&1)
[ $? -eq 1 ] && [ "$msg" = 'imgcmp: fatal - unknown option "-q" (usage: imgcmp [-j][-ppd n][-ft t][-e stops][-yl cd/m2][-yf deg][-n threads][-nf][-ny][-if][-E map.ext [-ow]] reference test [test ...]; - is standard input)' ] ||
	fail "unknown option: $msg"
echo "recon_imgcmp: ok"
