#!/bin/bash
# make-reference.sh: stock rpict's picture of text.rad (stock Radiance on PATH, its library with
# helvet.fnt on RAYPATH after ".", e.g. RAYPATH=.:/path/to/radiance/lib). Run from this folder.
# grad.hdr, the picture colorpict and mixpict read, was made with stock pcomb:
#   pcomb -x 8 -y 6 -e 'ro=x/7;go=y/5;bo=.25+.5*x*y/35' > grad.hdr
set -eu
oconv text.rad > text.oct
rpict -vf text.vf -x 320 -y 160 -ab 0 -pj 0 -ps 1 text.oct > text_ab0_pj0.hdr
rm text.oct
