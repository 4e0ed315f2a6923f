#!/bin/bash
# snapshot_pipeline.sh: snapshot in pipelines: the preview on stdout is a Radiance picture with its
# command and VIEW= header, -vf reads the view back from it, a scene on stdin and !commands work,
# and the named outputs are written in their formats.
set -u
. "$(dirname "$0")/lib/snapshot_test.sh"

# Pixel bytes after the resolution line, for comparing pictures whose headers differ.
pixels() { local off; off=$(grep -abo -m1 -- '-Y 48 +X 64' "$1" | cut -d: -f1); tail -c +$((off + 12)) "$1"; }

$s -w- -vf cornell.vf -vv 30 -x 64 -y 64 cornell.rad > std.hdr 2> err.txt
if [ "$(head -c 10 std.hdr)" = '#?RADIANCE' ] && grep -aq "^snapshot -w- -vf cornell.vf -vv 30 -x 64 -y 64 cornell.rad$" std.hdr &&
   grep -aq '^VIEW= -vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 30 ' std.hdr &&
   grep -aq '^FORMAT=32-bit_rle_rgbe$' std.hdr && grep -aq -- '^-Y 48 +X 64$' std.hdr && [ ! -s err.txt ]; then
	ok "preview on stdout: RGBE with command, VIEW= and the fitted size"
else
	bad "stdout picture header: $(head -c 300 std.hdr | tr -d '\0')"
fi

# The view read back from the picture gives the same pixels.
$s -w- -vf std.hdr -x 64 -y 64 -o back.hdr cornell.rad
if cmp -s <(pixels std.hdr) <(pixels back.hdr); then ok "-vf picture.hdr recovers the view"; else bad "-vf from the preview differs"; fi

# The scene on standard input.
$s -w- -vf cornell.vf -vv 30 -x 64 -y 64 -o stdin.hdr - < cornell.rad
if cmp -s <(pixels std.hdr) <(pixels stdin.hdr); then ok "scene on stdin"; else bad "scene on stdin differs"; fi

# !genbox | xform in a scene (our tools, found next to snapshot).
cp "$data/reference/box_plastic.rad" "$data/reference/box_plastic.vf" .
if $s -vf box_plastic.vf -x 32 -y 32 -o box.hdr box_plastic.rad && [ -s box.hdr ]; then ok "!commands"; else bad "box_plastic.rad with !genbox"; fi

# Named outputs: edge map PNG (8 bits), G-buffer EXR, float edge map, an OpenImageIO format.
if $s -w- -vf cornell.vf -x 64 -y 64 -o p.tif -E e.png -G g.exr cornell.rad && [ -s p.tif ] &&
   [ "$(head -c 4 e.png | tail -c 3)" = PNG ] && [ "$(head -c 4 g.exr | od -An -tx1 | tr -d ' ')" = 762f3101 ]; then
	ok "TIFF preview, PNG edge map, EXR G-buffer"
else
	bad "outputs: $(ls -l)"
fi
$s -w- -vf cornell.vf -x 64 -y 64 -G gz.exr -Gz+ cornell.rad
if [ "$(stat -c %s gz.exr)" -lt "$(stat -c %s g.exr)" ]; then ok "-Gz+ compresses"; else bad "-Gz+ is no smaller"; fi
if $s -defaults | grep -q '^-x  512'; then ok "-defaults"; else bad "-defaults"; fi
# -Eb sets the edge map's bits: 8 in a PGM, 32 in a PFM.
$s -w- -vf cornell.vf -x 32 -y 32 -Eb 8 -E e8.pgm cornell.rad && $s -w- -vf cornell.vf -x 32 -y 32 -Eb 32 -E e32.pfm cornell.rad
if [ "$(head -c 2 e8.pgm)" = P5 ] && [ "$(head -c 2 e32.pfm)" = Pf ]; then ok "-Eb 8 and -Eb 32"; else bad "-Eb: $(head -c 2 e8.pgm) $(head -c 2 e32.pfm)"; fi
if $s -defaults | grep -q '^-Eb 0'; then ok "-defaults names -Eb"; else bad "-defaults has no -Eb"; fi

exit $fail
