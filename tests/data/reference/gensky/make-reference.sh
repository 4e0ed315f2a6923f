#!/bin/bash
# make-reference.sh: stock gensky's output for each line of cases.txt (NN.sky), its -defaults, and
# stock rpict's pictures of room.rad lit by stock gensky (needs stock Radiance on PATH and its
# library on RAYPATH, e.g. RAYPATH=.:/path/to/radiance/lib). Run from this folder.
set -eu
n=0
while read -r line; do
	n=$((n + 1))
	gensky $line > "$(printf %02d $n).sky"
done < cases.txt
gensky -defaults > defaults.txt
gensky 3 21 14 -a 40 -o 105 -m 105 > room_sky.rad
oconv room_sky.rad room.rad > room.oct
rpict -vf room.vf -x 64 -y 48 -ab 0 -pj 0 -ps 1 room.oct > room_ab0_pj0.hdr
rpict -vf room.vf -x 64 -y 48 -ab 1 -aa 0 -ad 1024 -as 0 -pj 0 -ps 1 room.oct > room_ab1.hdr
rm room.oct
