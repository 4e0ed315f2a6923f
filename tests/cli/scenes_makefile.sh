#!/bin/bash
# scenes_makefile.sh: the scenes Makefile at a tiny size: every method runs, the report has both
# tables with the paper's figures, a second make does nothing, and a missing tool stops the batch
# with its name instead of a made-up result.
set -u
BIN=${QSR_BIN:?}; SRC=${QSR_SRC:?}
for t in qsrpict snapshot nconv imgcmp rad2pov; do
    [ -x "$BIN/$t" ] || { echo "scenes_makefile: SKIPPED: $t is not built in this configuration"; exit 0; }
done
command -v povray >/dev/null || { echo "scenes_makefile: povray (3.7) is not installed"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
args=(-C "$SRC/scenes" BIN="$BIN" OUTROOT="$tmp/out" SCENES=cornell RES=32 REPEAT=1 THREADS=1
      QSR_SWEEP="0.1:16:1 1.6:64:2" SRP_SWEEP="0.1" PS_SWEEP="4" NCONV_VARIANTS="nc ea" SWEEP_VARIANTS="nc")
fail=0
make -j2 "${args[@]}" > "$tmp/make.log" 2>&1 || { echo "scenes_makefile: make failed:"; tail -n 20 "$tmp/make.log"; exit 1; }
r=$tmp/out/res32_ab0_pj0/report.md
for want in "### Table 1: time and rays" "### Table 2: error against the reference" "| 5.76 | 262144 |" \
            "| 0.84% | 0.90% |" "cornell_error_time.png" "Adaptive srpict" "POV-Ray 3.7 twin"; do
    grep -qF -- "$want" "$r" || { echo "scenes_makefile: report lacks \"$want\""; fail=1; }
done
for f in cornell_error_time.png cornell_error_time.svg cornell/ref.hdr cornell/pov.hdr cornell/qsr_nc.json cornell/rcnc_t1.6_x64_n2.json; do
    [ -s "$tmp/out/res32_ab0_pj0/$f" ] || { echo "scenes_makefile: $f missing"; fail=1; }
done
# The reference row counts every pixel: 32 x 32 = 1024.
grep -q '^| Reference (qsrpict -ps 1, every pixel) | [0-9.]* | [-0-9.n/a]* | 1024 | 100.0 |' "$r" \
    || { echo "scenes_makefile: reference row wrong: $(grep '^| Reference' "$r")"; fail=1; }
make -q "${args[@]}" "$r" > /dev/null 2>&1 || { echo "scenes_makefile: a second make would redo work"; fail=1; }
# A result that goes missing is made again (and only then the report).
rm "$tmp/out/res32_ab0_pj0/cornell/ps4.json"
if make -q "${args[@]}" "$r" > /dev/null 2>&1; then echo "scenes_makefile: a missing result is not remade"; fail=1; fi
make "${args[@]}" > "$tmp/make3.log" 2>&1 || { echo "scenes_makefile: remake failed"; tail -n 5 "$tmp/make3.log"; fail=1; }
[ -s "$tmp/out/res32_ab0_pj0/cornell/ps4.json" ] || { echo "scenes_makefile: ps4.json not remade"; fail=1; }
# A tool that is missing: the batch stops and names it.
mkdir "$tmp/bin"; for t in qsrpict nconv imgcmp rad2pov genbox xform; do ln -s "$BIN/$t" "$tmp/bin/$t"; done
args[2]=BIN=$tmp/bin; args[3]=OUTROOT=$tmp/out2
if make "${args[@]}" > "$tmp/make2.log" 2>&1; then
    echo "scenes_makefile: make succeeded without snapshot"; fail=1
elif ! grep -q "scenes: $tmp/bin/snapshot does not exist" "$tmp/make2.log"; then
    echo "scenes_makefile: no clear message for the missing snapshot:"; tail -n 5 "$tmp/make2.log"; fail=1
fi
[ -e "$tmp/out2/res32_ab0_pj0/report.md" ] && { echo "scenes_makefile: a report was written without snapshot"; fail=1; }
# The farm target (GNU parallel on this host): at -ab 0 the tiles are the one process's bytes, and
# with EXACT=1 at -ab 1 too (one process reading the farm's ambient file).
if command -v parallel > /dev/null; then
    for ab in 0 1; do
        farm=(-C "$SRC/scenes" BIN="$BIN" OUTROOT="$tmp/farm" SCENES=cornell RES=32 AB=$ab ENGINE=parallel TILES=2x2 EXACT=1)
        if ! make "${farm[@]}" farm > "$tmp/farm$ab.log" 2>&1 ||
            ! grep -q "^scenes: farm cornell: 2x2 tiles on parallel, byte for byte the one-process picture" "$tmp/farm$ab.log"; then
            echo "scenes_makefile: make farm AB=$ab EXACT=1:"; tail -n 5 "$tmp/farm$ab.log"; fail=1
        fi
    done
else
    echo "scenes_makefile: GNU parallel is not installed: the farm target is not checked"
fi
[ $fail -eq 0 ] && echo "scenes_makefile: ok"
exit $fail
