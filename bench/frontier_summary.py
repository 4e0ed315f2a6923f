#!/usr/bin/env python3
"""frontier_summary.py: answers issue 16's goal from one bench/selective_frontier.sh table.

  frontier_summary.py frontier.tsv outdir

For each scene and cache setting: the error of rpict's default (-ps 4 -pt .05) is the target; a
point reaches it when its HDR-FLIP mean and its share of pixels above FLIP 0.1 are both at most
the target's (the warm points against the full render with the warm cache, the cold ones
against the reference). It names the cheapest -ps N -pt t setting (least wall time) reaching the target and
the best selective point reaching it, with the ratios of primary rays and wall time (goal: at most
0.5 and 0.67), and counts the selective points that some -ps point beats on both axes (error and
wall, error and rays). Writes summary.md and, with gnuplot, one frontier plot per scene and
setting (error against wall time and against primary rays; PNG and SVG).
"""
import csv
import math
import os
import shutil
import subprocess
import sys

RAY_GOAL = 0.5
WALL_GOAL = 0.67
TARGET = ("ps", "4:.05")
BASELINES = ("ps", "full")  # rpict's own sampling: -ps N -pt t, and -ps 1


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        raise ValueError(f"{path}: no rows")
    for r in rows:
        for k in ("wall_s", "cpu_s", "primary_rays", "flip_mean", "flip_above_0.1"):
            r[k] = float(r[k])
            if not math.isfinite(r[k]):
                raise ValueError(f"{path}: {r['scene']} {r['method']} {r['budget']}: {k} is not finite")
    return rows


def reaches(r, t):
    return r["flip_mean"] <= t["flip_mean"] * (1 + 1e-9) and r["flip_above_0.1"] <= t["flip_above_0.1"] * (1 + 1e-9)


def beats(a, b, axis):
    """a is at least as good as b in error and on the axis, and better in one."""
    le = a["flip_mean"] <= b["flip_mean"] and a[axis] <= b[axis]
    return le and (a["flip_mean"] < b["flip_mean"] or a[axis] < b[axis])


def pareto(points, axis):
    """The points no other point of the list beats (error against the axis), by the axis."""
    return sorted((p for p in points if not any(beats(q, p, axis) for q in points)), key=lambda p: p[axis])


def label(r):
    return f"{r['method']} {r['budget']}"


def group_summary(rows):
    """The goal's answer for one scene and setting, as a dict."""
    target = next((r for r in rows if (r["method"], r["budget"]) == TARGET), None)
    base = [r for r in rows if r["method"] in BASELINES]
    sel = [r for r in rows if r["method"] not in BASELINES]
    g = {"target": target, "sel": sel, "base": base}
    if target is None:
        return g
    ps_ok = [r for r in base if reaches(r, target)]
    g["ps"] = min(ps_ok, key=lambda r: (r["wall_s"], r["primary_rays"]))
    ok = [r for r in sel if reaches(r, target)]
    g["ok"] = ok
    if ok:
        g["best"] = min(ok, key=lambda r: (r["wall_s"], r["primary_rays"]))
        g["fewest"] = min(ok, key=lambda r: (r["primary_rays"], r["wall_s"]))
        g["goal"] = [r for r in ok if r["primary_rays"] <= RAY_GOAL * g["ps"]["primary_rays"]
                     and r["wall_s"] <= WALL_GOAL * g["ps"]["wall_s"]]
    g["beaten"] = {}
    for r in sel:
        n = g["beaten"].setdefault(r["method"], [0, 0, 0])
        n[0] += any(beats(b, r, "wall_s") for b in base)
        n[1] += any(beats(b, r, "primary_rays") for b in base)
        n[2] += 1
    return g


def ratio(a, b):
    return a / b if b > 0 else float("inf")


def point(r):
    return (f"`{label(r)}`: {r['primary_rays']:.0f} rays, {r['wall_s']:.2f} s, FLIP {r['flip_mean']:.4f}, "
            f"{100 * r['flip_above_0.1']:.2f}% above 0.1")


def write_plot(outdir, key, rows, target):
    """Error against wall time and against primary rays, each method's points and its frontier."""
    scene, setting = key
    stem = f"frontier_{scene}_{setting}"
    # A log axis has no room for the reference's own zero error: its point is left out.
    rows = [r for r in rows if r["flip_mean"] > 0]
    methods = list(dict.fromkeys(r["method"] for r in rows))
    dat = os.path.join(outdir, stem + ".dat")
    with open(dat, "w") as f:
        # Per method two blocks (gnuplot's index): every point by wall, its wall frontier; then
        # the same for rays. Columns: wall rays flip_mean.
        for m in methods:
            pts = [r for r in rows if r["method"] == m]
            for axis in ("wall_s", "primary_rays"):
                for block in (sorted(pts, key=lambda p: p[axis]), pareto(pts, axis)):
                    f.write(f"# {m} {axis}\n")
                    for p in block:
                        f.write(f"{p['wall_s']} {p['primary_rays']} {p['flip_mean']}\n")
                    f.write("\n\n")
    gp = os.path.join(outdir, stem + ".gp")
    with open(gp, "w") as f:
        f.write(f"# {stem}.gp: made by bench/frontier_summary.py from frontier.tsv\n")
        f.write("set logscale xy\nset grid\nset key outside right\nset ylabel 'HDR-FLIP mean'\n")
        tline = f"set arrow from graph 0, first {target['flip_mean']} to graph 1, first {target['flip_mean']} nohead dt 2\n" if target else ""
        for term, ext in (("pngcairo size 1500,560 font ',10'", "png"), ("svg size 1500,560", "svg")):
            # noenhanced: the methods' names keep their underscores.
            f.write(f"set terminal {term} noenhanced\nset output '{stem}.{ext}'\n")
            f.write(f"set multiplot layout 1,2 title '{scene}, {setting} cache: error against wall time and primary rays"
                    f" (points; lines: the frontier of each method; dashed: -ps 4 -pt .05)'\n")
            for i, (axis, col, xl) in enumerate((("wall", 1, "wall time (s)"), ("rays", 2, "primary rays"))):
                f.write(f"set xlabel '{xl}'\n{tline}")
                plots = []
                for j, m in enumerate(methods):
                    base = 4 * j + 2 * i
                    plots.append(f"'{stem}.dat' index {base} using {col}:3 with points pt {j % 13 + 1} lc {j + 1} notitle")
                    plots.append(f"'{stem}.dat' index {base + 1} using {col}:3 with lines lc {j + 1} title '{m}'")
                f.write("plot " + ", \\\n     ".join(plots) + "\n")
                f.write("unset arrow\n")
            f.write("unset multiplot\nset output\n")
    if shutil.which("gnuplot") is None:
        print(f"frontier_summary: no gnuplot: {gp} not drawn", file=sys.stderr)
        return []
    subprocess.run(["gnuplot", os.path.basename(gp)], cwd=outdir, check=True)
    return [stem + ".png", stem + ".svg"]


def side_by_side(rows):
    """Every point of each scene, one row per method and budget, the settings side by side."""
    out = []
    for scene in dict.fromkeys(r["scene"] for r in rows):
        rs = [r for r in rows if r["scene"] == scene]
        settings = list(dict.fromkeys(r["setting"] for r in rs))
        cell = {(r["setting"], r["method"], r["budget"]): r for r in rs}
        out += ["", f"Every point of {scene} (rays: primary rays; wall and CPU: seconds, guide and reconstruction included;"
                " FLIP: HDR-FLIP mean; >0.1: share of pixels above FLIP 0.1):", "",
                "| method | budget | " + " | ".join(f"{st} rays | {st} wall | {st} CPU | {st} FLIP | {st} >0.1" for st in settings) + " |",
                "|---|---|" + "---:|" * (5 * len(settings))]
        for m, b in dict.fromkeys((r["method"], r["budget"]) for r in rs):
            cells = []
            for st in settings:
                r = cell.get((st, m, b))
                cells += ([f"{r['primary_rays']:.0f}", f"{r['wall_s']:.2f}", f"{r['cpu_s']:.2f}", f"{r['flip_mean']:.4f}",
                           f"{100 * r['flip_above_0.1']:.2f}%"] if r else [""] * 5)
            out.append(f"| {m} | {b} | " + " | ".join(cells) + " |")
    return out


def main(argv):
    if len(argv) != 3:
        print("usage: frontier_summary.py frontier.tsv outdir", file=sys.stderr)
        return 1
    rows = read_table(argv[1])
    outdir = argv[2]
    groups = {}
    for r in rows:
        groups.setdefault((r["scene"], r["setting"]), []).append(r)
    lines = ["## Selective rendering against rpict's -ps: the frontier (bench/selective_frontier.sh)", "",
             "A point reaches the target when its HDR-FLIP mean and its share of pixels above FLIP 0.1"
             " are both at most those of `-ps 4 -pt .05`. Goal: the best selective point reaching it"
             f" needs at most {RAY_GOAL} of the primary rays and {WALL_GOAL} of the wall time of the"
             " cheapest `-ps N -pt t` reaching it. Wall times include snapshot and nconv.", ""]
    lines += ["| scene | cache | target (-ps 4 -pt .05) | cheapest -ps reaching it | best selective reaching it"
              " | rays ratio | wall ratio | CPU ratio | goal |", "|---|---|---|---|---|---|---|---|---|"]
    per_method = {}
    details = []
    for key, g_rows in groups.items():
        g = group_summary(g_rows)
        t = g["target"]
        if t is None:
            lines.append(f"| {key[0]} | {key[1]} | no `-ps 4 -pt .05` point | | | | | | |")
            continue
        ps = g["ps"]
        tcell = f"FLIP {t['flip_mean']:.4f}, {100 * t['flip_above_0.1']:.2f}%"
        pcell = f"`{label(ps)}` {ps['primary_rays']:.0f} rays, {ps['wall_s']:.2f} s"
        if g.get("best"):
            b = g["best"]
            goal = "met" if g["goal"] else "not met"
            lines.append(f"| {key[0]} | {key[1]} | {tcell} | {pcell} | `{label(b)}` {b['primary_rays']:.0f} rays,"
                         f" {b['wall_s']:.2f} s | {ratio(b['primary_rays'], ps['primary_rays']):.2f} |"
                         f" {ratio(b['wall_s'], ps['wall_s']):.2f} | {ratio(b['cpu_s'], ps['cpu_s']):.2f} | {goal} |")
        else:
            lines.append(f"| {key[0]} | {key[1]} | {tcell} | {pcell} | none reaches it | | | | not met |")
        details.append(f"- **{key[0]}, {key[1]}**: target {point(t)}; cheapest -ps {point(ps)}.")
        if g.get("best"):
            details.append(f"  Best selective (least wall) {point(g['best'])}; fewest rays {point(g['fewest'])}.")
            if g["goal"]:
                details.append("  Meeting the goal: " + "; ".join(f"`{label(r)}`" for r in g["goal"]) + ".")
        beaten = [f"{m} {n[0]}/{n[2]} (rays {n[1]}/{n[2]})" for m, n in g["beaten"].items()]
        details.append("  Selective points beaten by a -ps point in error and wall time (and in error and rays): "
                       + (", ".join(beaten) if beaten else "no selective points") + ".")
        # Per method: its best point reaching the target, as ratios to the cheapest -ps.
        for m in dict.fromkeys(r["method"] for r in g["sel"]):
            ok = [r for r in g.get("ok", []) if r["method"] == m]
            pm = per_method.setdefault(m, {})
            if ok:
                w = min(ok, key=lambda r: r["wall_s"])
                pm[key] = (ratio(w["primary_rays"], ps["primary_rays"]), ratio(w["wall_s"], ps["wall_s"]))
            else:
                pm[key] = None
        details.append(f"  Plot: `frontier_{key[0]}_{key[1]}.png`.")
    lines += ["", *details, "", "Each selective method's fastest point reaching the target, as (rays, wall) ratios to"
              " the cheapest -ps reaching it (worse than -ps where a ratio is above 1, or where it does not reach it):", ""]
    keys = list(groups)
    lines += ["| method | " + " | ".join(f"{s} {c}" for s, c in keys) + " | worse than -ps anywhere |",
              "|---" * (len(keys) + 2) + "|"]
    for m, pm in per_method.items():
        cells, worse = [], False
        for k in keys:
            v = pm.get(k)
            if v is None:
                cells.append("does not reach")
                worse = True
            else:
                cells.append(f"{v[0]:.2f}, {v[1]:.2f}")
                worse = worse or v[0] > 1 or v[1] > 1
        lines.append(f"| {m} | " + " | ".join(cells) + f" | {'yes' if worse else 'no'} |")
    lines += side_by_side(rows)
    plots = []
    for key, g_rows in groups.items():
        t = next((r for r in g_rows if (r["method"], r["budget"]) == TARGET), None)
        plots += write_plot(outdir, key, g_rows, t)
    if plots:
        lines += ["", *[f"![{p}]({p})" for p in plots if p.endswith(".png")]]
    notes = os.path.join(outdir, "notes.md")
    if os.path.exists(notes):
        with open(notes) as f:
            lines[2:2] = [f.read().rstrip("\n"), ""]
    text = "\n".join(lines) + "\n"
    path = os.path.join(outdir, "summary.md")
    if os.path.exists(path):
        print(f"frontier_summary: {path} exists (never replaced)", file=sys.stderr)
        return 1
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (OSError, ValueError, KeyError, subprocess.CalledProcessError) as e:
        print(f"frontier_summary: {e}", file=sys.stderr)
        sys.exit(1)
