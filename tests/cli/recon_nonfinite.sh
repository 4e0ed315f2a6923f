#!/bin/bash
# recon_nonfinite.sh: NaN and infinite pixel values are never silent: imgcmp counts them, warns
# and fails unless told to read them as 0 (-if); a guide holding them says so; nconv writes them
# as 0 and warns. Also: imgcmp reads a picture from standard input ("-"), nconv on a folder is a
# system error (exit 2).
set -u
. "$(dirname "$0")/lib/qsrpict_test.sh"
python3 - <<'PY'
import struct
w, h = 8, 4
def pfm(name, vals):
    with open(name, 'wb') as f:
        f.write(b'PF\n%d %d\n-1.0\n' % (w, h))
        f.write(struct.pack('<%df' % len(vals), *vals))
vals = [0.5] * (w * h * 3)
pfm('ref.pfm', vals)
bad = list(vals)
bad[4] = float('nan')   # pixel 1, green
bad[10] = float('inf')  # pixel 3, red
bad[11] = float('nan')  # pixel 3, blue
pfm('nan.pfm', bad)
w, h = 8, 8
g = [0.0] * (w * h * 3)
g[0] = g[1] = g[2] = float('nan')
g[30] = g[31] = g[32] = float('inf')
pfm('guide.pfm', g)
PY
ic="$bin/imgcmp"
out=$("$ic" -nf -ny ref.pfm nan.pfm 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -qx 'imgcmp: warning - nan.pfm: 2 non-finite pixels (NaN or infinite values): no metrics (-if reads them as 0)' &&
	! echo "$out" | grep -qi '^nan.pfm.*nan' && ok "imgcmp: non-finite pixels counted, warned of, a failure" || bad "imgcmp: rc $rc: $out"
out=$("$ic" -nf -ny -if ref.pfm nan.pfm 2>&1); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -qx 'imgcmp: warning - nan.pfm: 2 non-finite pixels (NaN or infinite values) read as 0' &&
	echo "$out" | awk '$1 == "nan.pfm" { ok = $2 != "nan" && $2 > 0 } END { exit !ok }' &&
	ok "imgcmp -if: read as 0, warned of, finite metrics" || bad "imgcmp -if: rc $rc: $out"
out=$("$ic" -nf -ny nan.pfm ref.pfm 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q '^imgcmp: warning - nan.pfm: 2 non-finite pixels' && ok "imgcmp: in the reference too" ||
	bad "imgcmp reference: rc $rc: $out"
# Standard input.
"$q" -vf cornell.vf -x 32 -y 32 -w- cornell.rad > a.hdr
"$ic" -nf -ny a.hdr a.hdr > file.txt || bad "imgcmp a a"
"$ic" -nf -ny - a.hdr < a.hdr > stdin.txt; rc=$?
[ $rc -eq 0 ] && [ "$(tail -n 1 stdin.txt | awk '{print $2}')" = 0 ] && ok "imgcmp - reads the reference from standard input" ||
	bad "imgcmp -: rc $rc: $(cat stdin.txt)"
"$ic" -nf -ny a.hdr - < a.hdr > stdin2.txt && grep -q '^- ' stdin2.txt && ok "and a test picture" || bad "imgcmp a -: $(cat stdin2.txt)"
# A guide: NaN and infinite values read as no edge, and said so.
"$q" -vf cornell.vf -x 8 -y 8 -E guide.pfm cornell.rad > g.hdr 2> g.err; rc=$?
[ $rc -eq 0 ] && grep -qx 'qsrpict: warning - guide.pfm: 2 non-finite guide pixels (NaN or infinite) read as 0, no edge there' g.err &&
	ok "a guide's non-finite values: warned of" || bad "guide: rc $rc: $(cat g.err)"
# nconv on a folder.
mkdir folder
out=$("$bin/nconv" folder 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q '^nconv: fatal - ' && ok "nconv on a folder: a system error, exit 2" || bad "nconv folder: rc $rc: $out"
exit $fail
