# tall_guide.py: the streaming tests' guide, a binary PGM of W x H: a block of 128 rows (a line
# across, 63 rows of posts every 128 columns from column OFFSET, 64 empty rows) repeated, the
# last one cut at H. Usage: python3 tall_guide.py W H [OFFSET] > guide.pgm
import sys

W, H = int(sys.argv[1]), int(sys.argv[2])
offset = int(sys.argv[3]) if len(sys.argv) > 3 else 5
line, zero = b'\xff' * W, bytes(W)
posts = bytes(255 if x % 128 == offset else 0 for x in range(W))
block = line + posts * 63 + zero * 64
out = sys.stdout.buffer
out.write(b'P5\n%d %d\n255\n' % (W, H))
for i in range(H // 128):
    out.write(block)
out.write(block[:W * (H % 128)])
