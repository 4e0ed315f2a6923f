#!/usr/bin/env python3
"""gen_mesh.py: large triangle inputs for bench/octree.sh, made the same way on every run.

    gen_mesh.py obj N OUT.obj   a wavy N x N grid of quads (2 N^2 triangles) with vertex normals
                                and (u,v), for obj2mesh
    gen_mesh.py rad N OUT.rad   N separate triangles (polygons) over a unit cube, for oconv -f
    gen_mesh.py oct N OUT.oct   the same triangles in OUT.rad and an unfrozen octree naming it, for
                                machines without stock oconv: its tree only lists the objects (511
                                to a leaf, in order), which qsr reads and stock would not render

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


def write_oct(n, path):
    rad = path[:-4] + ".rad" if path.endswith(".oct") else path + ".rad"
    write_rad(n, rad)
    nobj = n + 2  # two materials, then the triangles
    leaves = [list(range(2 + k, min(2 + k + 511, nobj))) for k in range(0, n, 511)]
    depth = 0
    while 8 ** depth < len(leaves):
        depth += 1
    out = bytearray(b"#?RADIANCE\ngen_mesh.py oct %d\nFORMAT=Radiance_octree\n\n" % n)
    out += (283 + 4).to_bytes(2, "big")  # oconv's magic number with 4-byte object indices
    for v in ("-1", "-1", "-1", "3"):  # the cube (qsr computes its own)
        out += v.encode() + b"\0"
    out += rad.split("/")[-1].encode() + b"\0\0"  # the scene file, then the end of the names
    out += nobj.to_bytes(4, "big")

    def node(level, first):  # a full tree of 8**depth leaves, filled in order
        nonlocal out
        if level == depth:
            objs = leaves[first] if first < len(leaves) else []
            if not objs:
                out += b"\0"
                return
            out += b"\1" + len(objs).to_bytes(4, "big")
            for o in objs:
                out += o.to_bytes(4, "big")
            return
        out += b"\2"
        for c in range(8):
            node(level + 1, first * 8 + c)

    node(0, 0)
    with open(path, "wb") as f:
        f.write(out)


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("obj", "rad", "oct"):
        sys.exit("usage: gen_mesh.py obj|rad|oct N OUT")
    n = int(sys.argv[2])
    {"obj": write_obj, "rad": write_rad, "oct": write_oct}[sys.argv[1]](n, sys.argv[3])


if __name__ == "__main__":
    main()
