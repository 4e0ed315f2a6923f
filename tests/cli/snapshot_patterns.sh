#!/bin/bash
# snapshot_patterns.sh: snapshot shows patterned surfaces at their pattern's mean colour (a
# brightfunc varying over the floor and a ball, a colorfunc tinting a wall): the -ab 0 preview's
# channel means within 5% of qsrpict's picture (the material colours alone: +69% to +285%).
set -u
BIN=${QSR_BIN:?}
[ -x "$BIN/snapshot" ] || { echo "snapshot_patterns: snapshot not built (QSR_SNAPSHOT=OFF)"; exit 0; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
cat > pat.rad <<'SCENE'
void light lamp 0 0 3 50 50 50
lamp sphere bulb 0 0 4 0 0 4 0.3
void brightfunc dim 2 .3+.2*sin(Px*4) . 0 0
dim plastic grey 0 0 5 .8 .8 .8 0 0
void colorfunc tint 4 1 .5 .2 . 0 0
tint plastic wall 0 0 5 .8 .8 .8 0 0
grey polygon floor 0 0 12 -3 -3 0 3 -3 0 3 3 0 -3 3 0
wall polygon back 0 0 12 -3 3 0 3 3 0 3 3 3 -3 3 3
grey sphere ball 0 0 4 -1 0 0.8 0.8
SCENE
V="-vp 0 -6 2 -vd 0 1 -0.2 -vu 0 0 1 -vh 50 -vv 40 -x 80 -y 64"
"$BIN/qsrpict" $V -ps 1 -pj 0 -ab 0 -w- pat.rad > q.hdr || { echo "FAIL qsrpict"; exit 1; }
"$BIN/snapshot" $V -o s.hdr pat.rad 2> s.err || { echo "FAIL snapshot: $(cat s.err)"; exit 1; }
if out=$("$BIN/pcompare" -m 0.05 q.hdr s.hdr); then
	echo "ok   patterns at their mean colour: $(echo "$out" | grep 'mean diff')"
else
	echo "FAIL $(echo "$out" | tr '\n' ' ')"; exit 1
fi
