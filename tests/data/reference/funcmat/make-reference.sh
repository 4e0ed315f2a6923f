#!/bin/bash
# make-reference.sh: stock rpict's pictures of funcmat.rad for tests/cli/mat_func.sh (stock
# Radiance on PATH, its library on RAYPATH after ".", e.g. RAYPATH=.:/path/to/radiance/lib).
# Run from this folder. Made with stock rpict 6.1 (Radiance bcffc2b5).
set -eu
oconv funcmat.rad > funcmat.oct
v="-vf funcmat.vf -x 120 -y 96"
rpict $v -ab 0 -pj 0 -ps 1 -ss 0 -st 1 funcmat.oct > funcmat_ab0_st1.hdr
rpict $v -ab 0 -pj 0 -ps 1 -ss 0 funcmat.oct > funcmat_ab0_ss0.hdr
rpict $v -ab 1 -ad 256 -as 64 -aa .1 -ps 1 funcmat.oct > funcmat_ab1.hdr
rm funcmat.oct
# The suite's WGMDfunc scene (../../../../../shared/radiance-tests from here) per pixel at -ab 0.
suite=../../../../../shared/radiance-tests
(cd $suite && oconv basic.mat diorama_walls.rad closed_end.rad front_cap.rad ringlight.rad \
	gymbal2.rad > /tmp/wgmdf_ref.oct && rpict -vp -2.60899 4.62728 2.52391 \
	-vd -1.11057 -1.64932 -1.10768 -vh 46.6777 -vv 46.6777 -x 96 -y 96 -ab 0 \
	-av 0.011 0.011 0.011 -pj 0 -ps 1 -ss 0 /tmp/wgmdf_ref.oct) > wgmdf_ab0.hdr
rm /tmp/wgmdf_ref.oct
