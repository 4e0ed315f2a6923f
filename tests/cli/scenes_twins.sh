#!/bin/bash
# scenes_twins.sh: the committed POV-Ray twins (scenes/*/NAME.pov, .ini) are exactly what rad2pov
# makes from the scene and its view today, and the room's twin renders like qsrpict (mean within 10%).
set -u
BIN=${QSR_BIN:?}; SRC=${QSR_SRC:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
for s in cornell room thin; do
    (cd "$SRC/scenes" && "$BIN/rad2pov" -vf $s/$s.vf -x 512 -y 512 -W "$tmp/$s.ini" $s/$s.rad > "$tmp/$s.pov" 2>/dev/null) \
        || { echo "scenes_twins: rad2pov failed on $s"; fail=1; continue; }
    # The first lines record the command, whose -W path differs; everything else must match.
    if ! diff <(tail -n +2 "$tmp/$s.pov") <(tail -n +2 "$SRC/scenes/$s/$s.pov") > /dev/null; then
        echo "scenes_twins: scenes/$s/$s.pov is stale: run make -C scenes twins"; fail=1
    fi
    if ! diff <(grep -v '^;' "$tmp/$s.ini") <(grep -v '^;' "$SRC/scenes/$s/$s.ini") > /dev/null; then
        echo "scenes_twins: scenes/$s/$s.ini is stale: run make -C scenes twins"; fail=1
    fi
done
command -v povray >/dev/null || { echo "scenes_twins: povray (3.7) is not installed"; exit 1; }
cd "$tmp"
V="-vf $SRC/scenes/room/room.vf -x 96 -y 96"
(cd "$SRC/scenes" && "$BIN/qsrpict" $V -ps 1 -pj 0 -ab 0 -w- room/room.rad) > q.hdr || fail=1
(cd "$SRC/scenes" && "$BIN/rad2pov" $V room/room.rad 2>/dev/null) > room96.pov || fail=1
povray +Iroom96.pov +Oroom96.hdr +W96 +H96 +FH -A -D > pov.log 2>&1 || { tail pov.log; fail=1; }
q=$(python3 "$SRC/scripts/hdrstat.py" q.hdr | awk '{ print $6 }')
p=$(python3 "$SRC/scripts/hdrstat.py" room96.hdr | awk '{ print $6 }')
awk -v a="$q" -v b="$p" 'BEGIN { d = (b - a) / a; printf "scenes_twins: room mean luminance qsrpict %s POV-Ray %s (%+.1f%%)\n", a, b, 100 * d; exit !(a > 0.05 && d < 0.10 && d > -0.10) }' || fail=1
exit $fail
