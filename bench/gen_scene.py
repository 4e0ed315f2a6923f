#!/usr/bin/env python3
"""gen_scene.py: a random valid Radiance scene, view and option set from a seed (the soak test's input).

    gen_scene.py SEED OUTDIR   writes OUTDIR/s.rad and prints the qsrpict arguments (view and options)

Every primitive, material, light and view type qsrpict reads is drawn with random but valid
arguments, so a crash, a NaN or a leak in a render of it is a bug, not bad input.
"""
import random
import sys


def main():
    seed, out = int(sys.argv[1]), sys.argv[2]
    g = random.Random(seed)

    def r(a, b):
        return g.uniform(a, b)

    def col(a=0.05, b=0.95):
        return "%.3f %.3f %.3f" % (r(a, b), r(a, b), r(a, b))

    def pt(s=4.0):
        return "%.4f %.4f %.4f" % (r(-s, s), r(-s, s), r(-s, s))

    lines = []
    mats = []
    surf_mats = []

    def mat(kind):
        name = "m%d" % len(mats)
        mats.append(name)
        if kind == "plastic":
            args = "5 %s %.3f %.3f" % (col(), r(0, 0.1), r(0, 0.3))
        elif kind == "metal":
            args = "5 %s %.3f %.3f" % (col(), r(0.3, 1), r(0, 0.3))
        elif kind == "trans":
            args = "7 %s %.3f %.3f %.3f %.3f" % (col(), r(0, 0.1), r(0, 0.2), r(0, 0.9), r(0, 1))
        elif kind == "mirror":
            args = "3 %s" % col(0.5, 0.95)
        elif kind == "glass":
            args = "3 %s" % col(0.6, 0.98)
        elif kind == "dielectric":
            args = "5 %s %.3f 0" % (col(0.6, 0.98), r(1.2, 1.8))
        elif kind == "light":
            args = "3 %s" % col(1, 50)
        elif kind == "glow":
            args = "4 %s %.3f" % (col(0.5, 10), g.choice([0, r(0.5, 5)]))
        elif kind == "illum":
            args = "3 %s" % col(1, 20)
        elif kind == "spotlight":
            args = "7 %s %.2f %s" % (col(5, 200), r(10, 120), pt(1))
        lines.append("void %s %s\n0\n0\n%s\n" % (kind, name, args))
        return name

    surface_kinds = ["plastic", "plastic", "metal", "trans", "mirror", "glass", "dielectric"]
    for _ in range(g.randint(1, 6)):
        surf_mats.append(mat(g.choice(surface_kinds)))
    light_mats = [mat(g.choice(["light", "light", "glow", "illum", "spotlight"]))
                  for _ in range(g.randint(0, 3))]

    nobj = 0

    def obj(m, kind):
        nonlocal nobj
        nobj += 1
        name = "o%d" % nobj
        if kind == "sphere" or kind == "bubble":
            args = "4 %s %.3f" % (pt(), r(0.1, 1.5))
        elif kind == "polygon":
            c = [r(-3, 3) for _ in range(3)]
            u = [r(-1, 1) for _ in range(3)]
            v = [r(-1, 1) for _ in range(3)]
            n = g.randint(3, 6)
            import math
            vs = []
            for i in range(n):
                a = 2 * math.pi * i / n
                s = r(0.5, 2)
                vs.append(" ".join("%.4f" % (c[k] + s * (math.cos(a) * u[k] + math.sin(a) * v[k]))
                                   for k in range(3)))
            args = "%d %s" % (3 * n, "  ".join(vs))
        elif kind in ("cone", "cup"):
            args = "8 %s %s %.3f %.3f" % (pt(), pt(), r(0, 1), r(0.05, 1))
        elif kind in ("cylinder", "tube"):
            args = "7 %s %s %.3f" % (pt(), pt(), r(0.05, 1))
        elif kind == "ring":
            r0 = r(0, 1)
            args = "8 %s %s %.3f %.3f" % (pt(), pt(1), r0, r0 + r(0.1, 1))
        elif kind == "source":
            args = "4 %s %.3f" % (pt(1), r(0.5, 10))
        lines.append("%s %s %s\n0\n0\n%s\n" % (m, kind, name, args))

    kinds = ["sphere", "polygon", "polygon", "cone", "cup", "cylinder", "tube", "ring", "bubble"]
    for _ in range(g.randint(1, 12)):
        obj(g.choice(surf_mats), g.choice(kinds))
    for m in light_mats:
        obj(m, g.choice(["sphere", "polygon", "ring", "source"] if "spot" not in m else ["sphere", "polygon"]))
    # a floor under most scenes, so the ambient cache has something to do
    if g.random() < 0.8:
        lines.append("%s polygon floor\n0\n0\n12 -8 -8 -4  8 -8 -4  8 8 -4  -8 8 -4\n" % surf_mats[0])
    with open(out + "/s.rad", "w") as f:
        f.write("# soak scene, seed %d\n" % seed)
        f.write("\n".join(lines))

    vt = g.choice("vvvvhlcas")
    vp = "%.3f %.3f %.3f" % (r(-9, 9), r(-9, -5), r(-3, 5))
    view = "-vt%s -vp %s -vd %.3f %.3f %.3f -vu 0 0 1 -vh %.1f -vv %.1f" % (
        vt, vp, -float(vp.split()[0]) + r(-1, 1), -float(vp.split()[1]) + r(-1, 1),
        -float(vp.split()[2]) + r(-1, 1), r(20, 90) if vt != "l" else r(5, 15),
        r(20, 90) if vt != "l" else r(5, 15))
    ab = g.choice([0, 0, 0, 1, 1, 2])
    opts = ["-ab %d" % ab, "-ps %d" % g.choice([1, 1, 2, 4, 8]),
            "-pt %.3f" % r(0.01, 0.2), "-pj %.2f" % g.choice([0, 0.67, 1]),
            "-dj %.2f" % g.choice([0, 0, 0.5, 1]), "-ds %.2f" % g.choice([0, 0.25, 0.5]),
            "-dt %.3f" % g.choice([0, 0.05, 0.2]), "-lr %d" % g.choice([-8, 2, 7, 12]),
            "-lw %g" % g.choice([1e-4, 1e-3, 0.01]), "-ad %d" % g.choice([16, 64, 128]),
            "-as %d" % g.choice([0, 8, 32]), "-aa %.2f" % g.choice([0.1, 0.2, 0.3] + ([0] if ab < 2 else [])),
            "-ss %.1f" % g.choice([0, 1, 4]), "-st %.2f" % g.choice([0, 0.15, 1]),
            "-dr %d" % g.choice([0, 1, 2]), "-av %s" % g.choice(["0 0 0", "0.01 0.01 0.01"])]
    if g.random() < 0.3:
        opts.append("-i")
    print(view + " " + " ".join(opts))


if __name__ == "__main__":
    main()
