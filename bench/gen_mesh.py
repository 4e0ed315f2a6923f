#!/usr/bin/env python3
"""gen_mesh.py: large triangle inputs for bench/octree.sh, made the same way on every run.

    gen_mesh.py obj N OUT.obj   a wavy N x N grid of quads (2 N^2 triangles) with vertex normals
                                and (u,v), for obj2mesh
    gen_mesh.py rad N OUT.rad   N separate triangles (polygons) over a unit cube, for oconv -f

The grid is a height field z = 0.05 sin(6x) cos(5y) over the unit square, its normals analytic,
its (u,v) the grid position; the triangles of the .rad file are small, random (fixed seed) and
alternate between two materials, so the octree holds N objects and two modifiers.
"""
import math
import random
import sys


def write_obj(n, path):
    h = 1.0 / n
    with open(path, "w") as f:
        out = f.write
        out("# gen_mesh.py obj %d\n" % n)
        for j in range(n + 1):
            y = j * h
            rows = []
            for i in range(n + 1):
                x = i * h
                z = 0.05 * math.sin(6 * x) * math.cos(5 * y)
                rows.append("v %.6f %.6f %.6f\n" % (x, y, z))
            out("".join(rows))
        for j in range(n + 1):
            y = j * h
            rows = []
            for i in range(n + 1):
                x = i * h
                dzdx = 0.3 * math.cos(6 * x) * math.cos(5 * y)
                dzdy = -0.25 * math.sin(6 * x) * math.sin(5 * y)
                ln = math.sqrt(dzdx * dzdx + dzdy * dzdy + 1)
                rows.append("vn %.6f %.6f %.6f\n" % (-dzdx / ln, -dzdy / ln, 1 / ln))
            out("".join(rows))
        for j in range(n + 1):
            out("".join("vt %.6f %.6f\n" % (i * h, j * h) for i in range(n + 1)))
        out("usemtl grid\n")
        for j in range(n):
            rows = []
            for i in range(n):
                a = j * (n + 1) + i + 1
                b, c, d = a + 1, a + n + 2, a + n + 1
                rows.append("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, b, b, b, c, c, c))
                rows.append("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, c, c, c, d, d, d))
            out("".join(rows))


def write_rad(n, path):
    g = random.Random(15)
    with open(path, "w") as f:
        f.write("# gen_mesh.py rad %d\n" % n)
        f.write("void plastic red\n0\n0\n5 .6 .2 .2 0 0\n")
        f.write("void plastic grey\n0\n0\n5 .5 .5 .5 .02 .05\n")
        size = 2.0 / math.sqrt(n)  # triangles about as large as the cube's face over sqrt(n)
        for k in range(n):
            cx, cy, cz = g.random(), g.random(), g.random()
            pts = []
            for _ in range(3):
                pts.append("%.6f %.6f %.6f" % (cx + size * (g.random() - 0.5),
                                               cy + size * (g.random() - 0.5),
                                               cz + size * (g.random() - 0.5)))
            f.write("%s polygon t%d\n0\n0\n9 %s\n" % ("red" if k % 2 else "grey", k, " ".join(pts)))


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("obj", "rad"):
        sys.exit("usage: gen_mesh.py obj|rad N OUT")
    n = int(sys.argv[2])
    (write_obj if sys.argv[1] == "obj" else write_rad)(n, sys.argv[3])


if __name__ == "__main__":
    main()
