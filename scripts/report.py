#!/usr/bin/env python3
"""report.py: writes report.md and the error-against-time plots for one batch of scenes/Makefile.

usage: report.py [--name N] [--res R] [--ab A] [--pj P] [--threads T] [--methods "m1 m2 ..."] OUTDIR scene...
       report.py --tables-only OUTDIR scene...    (prints the paper's Tables 1 and 2 for the scenes)

OUTDIR holds one folder per scene with, per method, NAME.rec (wall time, rays and samples from
scenes/tools/timed.sh) and NAME.json (imgcmp -j against ref.hdr). The paper is Yang, Debattista and
Chalmers 2006, section 5; its figures are in PAPER below, copied from its Tables 1 and 2.
"""
import json
import os
import re
import shutil
import subprocess
import sys

# The paper's Table 1 (seconds, rays) and Table 2 (average VDP error, % of error pixels).
PAPER = {
    "cornell": {
        "title": "Cornell Box",
        "t1": {"ref": (5.76, 262144), "srpict": (1.56, 72947), "qsr": (0.44, 21445)},
        "t2": {"srpict": (0.22, 0.28), "qsr": (0.84, 0.90)},
    },
    "room": {
        "title": "Room Scene (table test room)",
        "t1": {"ref": (75.75, 262144), "srpict": (54.17, 149039), "qsr": (10.6, 33322)},
        "t2": {"srpict": (0.17, 0.62), "qsr": (0.58, 0.37)},
    },
}

LABELS = {
    "ref": "Reference (qsrpict -ps 1, every pixel)",
    "ps4": "rpict-style adaptive (qsrpict -ps 4, rpict's default)",
    "srpict": "Adaptive srpict (qsrpict -Em adaptive, 4x4 + edges)",
    "qsr_samples": "qsrpict (quadtree on snapshot's edge map)",
    "corners": "qsrpict -Em corners (the quadtree sampled at its leaves' corners, beyond the paper)",
    "pov": "POV-Ray 3.7 twin (rad2pov, 1 ray per pixel)",
    "floor": "*the reference's noise floor: every pixel, 4x the ambient rays, half -aa (untimed, not a method)*",
}
NCONV_LABELS = {
    "nc": "normalized convolution (the paper's)",
    "ncL": "normalized convolution on log values",
    "vnc": "variable-scale normalized convolution",
    "ea": "edge-aware normalized convolution (edge map)",
    "eag": "edge-aware normalized convolution (edge map and G-buffer)",
    "pp": "OpenImageIO push-pull",
}


def read_rec(path):
    rec = {}
    try:
        with open(path) as f:
            for line in f:
                k, _, v = line.rstrip("\n").partition("=")
                rec[k] = v
    except OSError:
        return None
    for k in ("wall",):
        rec[k] = float(rec[k]) if rec.get(k) else None
    for k in ("rays", "samples"):
        rec[k] = int(rec[k]) if rec.get(k) else None
    return rec


def read_metrics(path):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError):
        return None, None
    return j["results"][0], j


def fmt(v, spec, none="n/a"):
    return none if v is None else format(v, spec)


class Scene:
    def __init__(self, outdir, name):
        self.name = name
        self.dir = os.path.join(outdir, name)
        self.rec = {}
        self.met = {}
        self.conditions = None
        for f in sorted(os.listdir(self.dir)):
            base, ext = os.path.splitext(f)
            p = os.path.join(self.dir, f)
            if ext == ".rec":
                self.rec[base] = read_rec(p)
            elif ext == ".json":
                m, j = read_metrics(p)
                if m is not None:
                    self.met[base] = m
                    self.conditions = j
        ref = self.rec.get("ref")
        self.pixels = None
        if ref and ref.get("cmd"):
            x = re.search(r"-x (\d+)", ref["cmd"])
            y = re.search(r"-y (\d+)", ref["cmd"])
            if x and y:
                self.pixels = int(x.group(1)) * int(y.group(1))

    def wall(self, *names):
        t = 0.0
        for n in names:
            r = self.rec.get(n)
            if not r or r.get("wall") is None:
                return None
            t += r["wall"]
        return t


def sweep_points(scene, prefix):
    """(id, render record name, reconstruction name) for sweep points with this prefix."""
    out = []
    for m in scene.met:
        if m.startswith(prefix):
            out.append(m)
    return out


def sweep_key(mid):
    # rcnc_t0.4_x32_n1 -> (0.4, 32, 1)
    m = re.search(r"t([0-9.]+)_x(\d+)_n(\d+)", mid)
    return (float(m.group(1)), int(m.group(2)), int(m.group(3))) if m else (0, 0, 0)


def table1(sc, variants, startup):
    P = PAPER.get(sc.name, {}).get("t1", {})
    ref_t = sc.wall("ref")
    ref_n = (ref_t - startup) if (ref_t is not None and startup is not None) else None
    rows = []
    rows.append("| method | wall s | wall s less process start | pixels traced (primary rays) | % of pixels | all rays | speed-up vs reference (wall; less start) | paper: time s | paper: rays | paper: speed-up |")
    rows.append("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|")

    def add(label, t, samples, rays, paper_key, start=startup):
        pct = None
        if samples is not None and sc.pixels:
            pct = 100.0 * samples / sc.pixels
        net = (t - start) if (t is not None and start is not None) else None
        sp = (ref_t / t) if (ref_t and t) else None
        spn = (ref_n / net) if (ref_n and net and net > 0) else None
        pt, pr = P.get(paper_key, (None, None)) if paper_key else (None, None)
        psp = (P["ref"][0] / pt) if (pt and "ref" in P) else None
        rows.append("| %s | %s | %s | %s | %s | %s | %s; %s | %s | %s | %s |" % (
            label, fmt(t, ".3f"), fmt(net, ".3f"), fmt(samples, "d"), fmt(pct, ".1f"), fmt(rays, "d"),
            fmt(sp, ".2f"), fmt(spn, ".2f"), fmt(pt, ".2f", ""), fmt(pr, "d", ""), fmt(psp, ".1f", "")))

    r = sc.rec.get("ref") or {}
    add(LABELS["ref"], sc.wall("ref"), sc.pixels, r.get("rays"), "ref")
    r = sc.rec.get("ps4") or {}
    add(LABELS["ps4"], sc.wall("ps4"), r.get("samples"), r.get("rays"), None)
    r = sc.rec.get("srpict") or {}
    add(LABELS["srpict"], sc.wall("srpict"), r.get("samples"), r.get("rays"), "srpict")
    r = sc.rec.get("qsr_samples") or {}
    add(LABELS["qsr_samples"], sc.wall("qsr_samples"), r.get("samples"), r.get("rays"), "qsr")
    r = sc.rec.get("corners") or {}
    if r:
        add(LABELS["corners"], sc.wall("corners"), r.get("samples"), r.get("rays"), None)
    r = sc.rec.get("pov") or {}
    # One camera ray per pixel (antialiasing off); POV-Ray's own pixel count adds radiosity's pretrace.
    add(LABELS["pov"], sc.wall("pov"), sc.pixels if r else None, r.get("rays"), None, start=None)
    extra = []
    if startup is not None:
        extra.append("process start of qsrpict (`qsrpict -version`: loading the program and its shared libraries): "
                     "%.3f s, paid by every qsrpict run above and taken off in the third column" % startup)
    snap = sc.wall("snapshot")
    extra.append("snapshot (preview, edge map, G-buffer; shared by srpict and qsrpict): %s s" % fmt(snap, ".3f"))
    for v in variants:
        t = sc.wall("qsr_" + v)
        if t is not None:
            extra.append("nconv -M %s: %s s" % (v if v != "ncL" else "nc -L", fmt(t, ".3f")))
    tq = sc.wall("qsr_samples")
    tn = sc.wall("qsr_nc")
    if tq is not None and tn is not None and snap is not None:
        extra.append("qsrpict's whole pipeline (snapshot + quadtree render + nconv nc): %.3f s, %.2fx faster than the reference"
                     % (snap + tq + tn, (ref_t / (snap + tq + tn)) if ref_t else 0))
    return "\n".join(rows) + "\n\n" + "".join("* %s\n" % e for e in extra)


def table2(sc, variants):
    P = PAPER.get(sc.name, {}).get("t2", {})
    rows = []
    rows.append("| method vs reference | mean perceptual error (HDR-FLIP mean) | % error pixels (Yee) | % pixels FLIP > t | RMSE | rel. RMSE | SSIM | paper: average VDP error | paper: % error pixels |")
    rows.append("|---|--:|--:|--:|--:|--:|--:|--:|--:|")

    def add(label, mid, paper_key):
        m = sc.met.get(mid)
        pv, pp = P.get(paper_key, (None, None)) if paper_key else (None, None)
        if m is None:
            rows.append("| %s | not run | | | | | | %s | %s |" % (label, fmt(pv, ".2f", ""), fmt(pp, ".2f", "")))
            return
        rows.append("| %s | %.2f%% | %.2f%% | %.2f%% | %.4g | %.4g | %.4f | %s | %s |" % (
            label, 100 * m["flip_mean"], 100 * m["yee_failed_share"], 100 * m["flip_share_above"], m["rmse"],
            m["rel_rmse"], m["ssim"], fmt(pv, ".2f", "") + ("%" if pv is not None else ""),
            fmt(pp, ".2f", "") + ("%" if pp is not None else "")))

    add(LABELS["ps4"], "ps4", None)
    add(LABELS["srpict"], "srpict", "srpict")
    for v in variants:
        add("qsrpict + nconv %s" % NCONV_LABELS.get(v, v), "qsr_" + v, "qsr" if v == "nc" else None)
    if "corners" in sc.met:
        add(LABELS["corners"], "corners", None)
    add(LABELS["pov"], "pov", None)
    if "floor" in sc.met:
        add(LABELS["floor"], "floor", None)
    return "\n".join(rows) + "\n"


def curves(sc):
    """name -> list of (time, flip, rmse, label), in the order of the budget (rays traced)."""
    c = {}
    budget = {}

    def point(curve, mid, t, label, rec=None):
        m = sc.met.get(mid)
        if m is None or t is None:
            return
        r = sc.rec.get(rec or mid) or {}
        c.setdefault(curve, []).append((t, m["flip_mean"], m["rmse"], label))
        budget[(curve, label)] = r.get("rays") or 0

    for mid in sc.met:
        if re.fullmatch(r"ps\d+", mid):
            point("rpict -ps N", mid, sc.wall(mid), mid)
        elif mid.startswith("srpict_t"):
            point("srpict (threshold sweep)", mid, sc.wall(mid), mid)
        elif mid.startswith("cq_"):
            point("qsrpict -Em corners (budget sweep)", mid, sc.wall(mid), mid[3:])
        else:
            m = re.fullmatch(r"rc([A-Za-z]+)_(t.*)", mid)
            if m:
                v, spec = m.group(1), m.group(2)
                point("qsrpict + nconv %s (budget sweep)" % v, mid, sc.wall("sw_" + spec, mid), spec, "sw_" + spec)
    point("POV-Ray twin", "pov", sc.wall("pov"), "pov")
    for k in c:
        c[k].sort(key=lambda p: budget[(k, p[3])])
    return c


def plot(sc, outdir):
    if not shutil.which("gnuplot"):
        return None, "gnuplot is not installed: no plot"
    c = curves(sc)
    if not c:
        return None, "no sweep points measured: no plot"
    dat = os.path.join(outdir, "%s_error_time.dat" % sc.name)
    names = list(c.keys())
    with open(dat, "w") as f:
        for n in names:
            f.write("# %s\n" % n)
            for t, fl, rm, lab in c[n]:
                f.write("%.6g %.6g %.6g %s\n" % (t, max(fl, 1e-6), max(rm, 1e-9), lab))
            f.write("\n\n")
    ref_t = sc.wall("ref")
    base = os.path.join(outdir, "%s_error_time" % sc.name)
    title = PAPER.get(sc.name, {}).get("title", sc.name)
    script = []
    for term, ext in (("pngcairo size 1200,520 font ',10'", "png"), ("svg size 1200,520 font ',10'", "svg")):
        script.append("set terminal %s" % term.replace("520", "600"))
        script.append("set output '%s.%s'" % (base, ext))
        script.append("set multiplot layout 1,2 title '%s: error against wall time (reference: %s s)'"
                      % (title, fmt(ref_t, ".2f")))
        # Log time: the selective methods crowd below the reference's time, POV-Ray lies far right.
        ts = [p[0] for n in names for p in c[n] if p[0] > 0] + ([ref_t] if ref_t else [])
        script.append("set xrange [%g:%g]" % (0.8 * min(ts), 1.25 * max(ts)))
        script.append("set logscale xy; set grid; set key below font ',9'")
        script.append("set xtics (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100)")
        script.append("set xlabel 'wall time (s, log scale): render + reconstruction' offset 0,0.6")
        if ref_t:
            script.append("set arrow 1 from %g, graph 0 to %g, graph 1 nohead dt 2 lc rgb 'black'" % (ref_t, ref_t))
            script.append("set label 1 'reference' at %g, graph 0.95 right offset -0.5,0" % ref_t)
        fm = sc.met.get("floor")
        for col, ylabel in ((2, "mean HDR-FLIP error"), (3, "RMSE (W/sr/m^2)")):
            script.append("set ylabel '%s'" % ylabel)
            parts = []
            if fm:  # the reference's own noise, as a line
                parts.append("%g with lines dt 3 lc rgb 'gray40' title \"reference's noise floor\""
                             % max(fm["flip_mean" if col == 2 else "rmse"], 1e-9))
            for i, n in enumerate(names):
                parts.append("'%s' index %d using 1:%d with linespoints pt %d title '%s'" % (dat, i, col, 5 + i, n))
            script.append("plot " + ", ".join(parts))
        script.append("unset multiplot")
        script.append("unset arrow 1; unset label 1")
    gp = base + ".gp"
    with open(gp, "w") as f:
        f.write("\n".join(script) + "\n")
    r = subprocess.run(["gnuplot", gp], capture_output=True, text=True)
    if r.returncode != 0:
        return None, "gnuplot failed: " + r.stderr.strip()
    return base, None


def figure4(sc, outdir):
    """PNG copies of the preview, edge map, quadtree, chosen pixels and reconstruction."""
    if not shutil.which("oiiotool"):
        return []
    out = []
    ref_m = sc.met.get("qsr_nc") and None
    scale = 1.0
    try:
        # One exposure for every radiance picture: the reference's mean maps to 0.3 before sRGB.
        r = subprocess.run(["oiiotool", os.path.join(sc.dir, "ref.hdr"), "--printstats"], capture_output=True, text=True)
        m = re.search(r"Stats Avg: ([0-9.e+-]+) ([0-9.e+-]+) ([0-9.e+-]+)", r.stdout)
        if m:
            avg = (float(m.group(1)) + float(m.group(2)) + float(m.group(3))) / 3
            scale = 0.3 / avg if avg > 0 else 1.0
    except OSError:
        return []
    for lab, src, radiance in (("snapshot preview", "preview.hdr", True), ("edge map", "edges.hdr", False),
                               ("quadtree", "quadtree.png", False), ("pixels traced", "samples.png", False),
                               ("qsrpict + nconv nc", "qsr_nc.hdr", True), ("reference", "ref.hdr", True)):
        p = os.path.join(sc.dir, src)
        if not os.path.exists(p):
            continue
        dst = "%s_fig_%s.png" % (sc.name, os.path.splitext(src)[0])
        cmd = ["oiiotool", p]
        if radiance:
            cmd += ["--mulc", "%g" % scale, "--colorconvert", "linear", "sRGB"]
        cmd += ["--resize", "256x0", "-d", "uint8", "-o", os.path.join(outdir, dst)]
        if subprocess.run(cmd, capture_output=True).returncode == 0:
            out.append((lab, dst))
    return out


def below_others(sc):
    """Whether qsrpict's curves lie below every other curve: for each other method's point, the best
    qsrpict point (any of its curves) no slower than it, by FLIP and by RMSE. Returns (lines, the
    number of points, how many of them qsrpict is below on both metrics)."""
    c = curves(sc)
    q = [k for k in c if k.startswith("qsrpict")]
    if not q:
        return None, 0, 0
    lines = []
    n = below = 0
    for other in c:
        if other.startswith("qsrpict"):
            continue
        for t, fl, rm, lab in c[other]:
            n += 1
            verdicts = []
            both = True
            for col, name, val in ((1, "FLIP", fl), (2, "RMSE", rm)):
                best = None
                for k in q:
                    for p in c[k]:
                        if p[0] <= t and (best is None or p[col] < best[0][col]):
                            best = (p, k)
                if best is None:
                    verdicts.append("%s: no qsrpict point is as fast" % name)
                    both = False
                    continue
                p, k = best
                ok = p[col] <= val
                both = both and ok
                verdicts.append("%s %.4g: best no slower %s %s (%.3f s) %.4g, %s"
                                % (name, val, k.split(" (")[0], p[3], p[0], p[col], "below" if ok else "ABOVE"))
            below += both
            lines.append("%s %s (%.3f s): %s" % (other, lab, t, "; ".join(verdicts)))
    return lines, n, below


def conditions_text(sc):
    j = sc.conditions or {}
    return ("HDR-FLIP at %s pixels per degree (its default viewing distance: a 0.7 m distance from a 24-inch 4K "
            "monitor), error threshold %s for the share of pixels; Yee's perceptual test (OpenImageIO compare_Yee) "
            "at an adaptation luminance of %s cd/m^2 and a %s degree field of view; PSNR and SSIM on %s. Radiance "
            "values are used as they are (W/sr/m^2; x 179 gives cd/m^2)." % (
                fmt(j.get("ppd"), ".1f"), j.get("flip_threshold", "n/a"), j.get("yee_luminance", "n/a"),
                j.get("yee_fov", "n/a"), j.get("tone_mapping", "n/a")))


def cpu_text():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores" % (model, os.cpu_count() or 1)


def main(argv):
    args = {"name": "full", "res": "?", "ab": "?", "pj": "?", "threads": "?", "methods": ""}
    tables_only = False
    rest = []
    i = 1
    while i < len(argv):
        a = argv[i]
        if a == "--tables-only":
            tables_only = True
        elif a.startswith("--") and a[2:] in args:
            args[a[2:]] = argv[i + 1]
            i += 1
        else:
            rest.append(a)
        i += 1
    if len(rest) < 2:
        sys.stderr.write(__doc__)
        return 1
    outdir, scenes = rest[0], rest[1:]
    try:
        loaded = [Scene(outdir, s) for s in scenes]
    except OSError as e:
        sys.stderr.write("report.py: fatal - %s\n" % e)
        return 1
    variants = []
    for sc in loaded:
        for m in sc.met:
            if m.startswith("qsr_") and m[4:] not in variants:
                variants.append(m[4:])
    order = ["nc", "ncL", "vnc", "ea", "pp"]
    variants.sort(key=lambda v: order.index(v) if v in order else 99)

    st = read_rec(os.path.join(outdir, "startup.rec"))
    startup = st.get("wall") if st else None

    if tables_only:
        for sc in loaded:
            title = PAPER.get(sc.name, {}).get("title", sc.name)
            print("\n%s, Table 1 (time and rays):\n" % title)
            print(table1(sc, variants, startup))
            print("%s, Table 2 (error against the reference):\n" % title)
            print(table2(sc, variants))
        return 0

    md = []
    md.append("# Results: the paper's section 5 reproduced (%s batch)\n" % args["name"])
    md.append("Made by `scripts/report.py` from `scenes/%s`; every number below is read from the files there.\n"
              % outdir)
    md.append("## Protocol\n")
    md.append("* Every method renders the same scene file with the same view file, at %s x %s pixels, with the "
              "same pixel jitter (`-pj %s`), ambient setting (`-ab %s`) and rpict defaults for everything else; "
              "the reference traces one ray through every pixel (`-ps 1`). Jitter alone moves every edge (stock "
              "rpict at `-pj .67` against `-pj 0` differs on about 9%% of the Cornell box's pixels), so one "
              "setting is used for all." % (args["res"], args["res"], args["pj"], args["ab"]))
    md.append("* Times are wall-clock seconds of each step as a whole process (scene reading included), "
              "measured one step at a time (the steps hold a lock, so `make -j2` never runs two timed steps "
              "together), with %s threads on %s. The paper's times are one Pentium IV 2.8 GHz; compare "
              "speed-ups, not seconds." % (args["threads"], cpu_text()))
    md.append("* As in the paper, qsrpict's and srpict's times are those of the selective render; snapshot's "
              "preview and nconv's reconstruction are listed beside them. Rays: the paper counts one per "
              "traced pixel (262144 = 512 x 512 for its references), which is our *pixels traced* column; "
              "*all rays* adds shadow, reflection and transmission rays.")
    if loaded and loaded[0].conditions:
        md.append("* Viewing conditions for the metrics: " + conditions_text(loaded[0]))
    md.append("* The paper's Table 2 used Daly's VDP; we report HDR-FLIP's mean as the *mean perceptual error* "
              "and the share of pixels failing Yee's perceptual test as the *% error pixels*, with FLIP's share "
              "above its threshold, RMSE and SSIM beside them.\n")
    for sc in loaded:
        title = PAPER.get(sc.name, {}).get("title", sc.name)
        md.append("## %s (`scenes/%s`)\n" % (title, sc.name))
        md.append("### Table 1: time and rays\n")
        md.append(table1(sc, variants, startup))
        md.append("### Table 2: error against the reference\n")
        md.append(table2(sc, variants))
        base, err = plot(sc, outdir)
        md.append("### Error against time\n")
        if base:
            rel = os.path.basename(base)
            md.append("![%s: error against time](%s.png)\n\n(also `%s.svg`; the points are in `%s.dat`)\n"
                      % (title, rel, rel, rel))
        else:
            md.append("(%s)\n" % err)
        lines, n, below = below_others(sc)
        if lines:
            md.append("Does qsrpict's curve lie below every other? For each point of another method, the best "
                      "qsrpict point (of any of its curves) that is no slower, by FLIP and by RMSE: qsrpict is "
                      "below on both at **%d of %d** points.\n" % (below, n))
            md.extend("* %s" % l for l in lines)
            fm = sc.met.get("floor")
            if fm:
                md.append("* The reference's noise floor: a render of every pixel with 4x the ambient rays and half "
                          "the cache's -aa differs from the reference by FLIP %.4f, RMSE %.4g. Every picture made "
                          "with its own ambient records is expected to differ by about that much; differences "
                          "between methods below it are the reference's noise, not their accuracy."
                          % (fm["flip_mean"], fm["rmse"]))
            md.append("")
        figs = figure4(sc, outdir)
        if figs:
            md.append("### The pipeline's pictures (the paper's figure 4)\n")
            md.append(" ".join("![%s](%s)" % (lab, f) for lab, f in figs) + "\n")
            md.append("Left to right: %s.\n" % ", ".join(lab for lab, f in figs))
        md.append("### What differs from the paper, and why\n")
        md.append(differences(sc, args))
    md.extend(frontier_section(outdir))
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return 0


def frontier_section(outdir):
    """make -C scenes frontier's summary (bench/selective_frontier.sh), where this folder has one."""
    path = os.path.join(outdir, "frontier", "summary.md")
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return []
    body = text.split("\n", 1)[1] if text.startswith("## ") else text
    # Its plots lie beside it, in frontier/.
    body = re.sub(r"\]\((frontier_[^)]*)\)", r"](frontier/\1)", body)
    return ["## The frontier: every method's budget against rpict's `-ps` (issue 16)\n",
            "From `frontier/summary.md` (`make -C scenes frontier`); the points are in `frontier/frontier.tsv`.\n",
            body]


def differences(sc, args):
    P = PAPER.get(sc.name, {})
    out = []
    ref_t = sc.wall("ref")
    t1 = P.get("t1", {})
    ref = sc.rec.get("ref") or {}
    if ref_t and sc.pixels and ref.get("rays") and "ref" in t1:
        ours_us, paper_us = 1e6 * ref_t / sc.pixels, 1e6 * t1["ref"][0] / t1["ref"][1]
        out.append("* Our reference costs %.2f us and %.1f rays per pixel (`-ab %s`, %s threads); the paper's cost "
                   "%.0f us per pixel on one Pentium IV. %s" % (
                       ours_us, ref["rays"] / sc.pixels, args["ab"], args["threads"], paper_us,
                       "The cheaper a pixel, the less there is to save by skipping pixels, and the more the fixed "
                       "costs every run pays (reading the scene, building the BVH, reading the guide, writing the "
                       "picture) weigh." if ours_us < paper_us else
                       "Our pixels cost more than the paper's, so skipping them saves at least as much."))
    if sc.name == "cornell":
        out.append("* The paper says it used Radiance's default settings. Its reference, 5.76 s for 512 x 512 on a "
                   "2.8 GHz Pentium IV, fits stock rpict's default `-ab 0` (0.67 s on the 2-core machine that made "
                   "tests/data/reference/cornell) far better than `-ab 1` (42-51 s there): the paper's pixels were "
                   "probably direct light only, where a pixel costs a few rays.")
    for key, rec, label in (("srpict", "srpict", "srpict"), ("qsr", "qsr_samples", "qsrpict")):
        ours = sc.wall(rec)
        if key in t1 and ours and ref_t:
            out.append("* %s speed-up over the reference: ours %.2fx, the paper's %.1fx." % (
                label, ref_t / ours, t1["ref"][0] / t1[key][0]))
    r = sc.rec.get("qsr_samples") or {}
    if r.get("samples") and sc.pixels:
        out.append("* qsrpict traced %.1f%% of the pixels; the paper's traced 8%% (Cornell) and 13%% (room) at "
                   "512 x 512. The share depends on how thick snapshot's edges are and on the quadtree's leaf sizes."
                   % (100.0 * r["samples"] / sc.pixels))
    out.append("* The paper's VDP numbers and our FLIP/Yee numbers measure different things on different scales; "
               "only the ranking of the methods and their order of magnitude can be compared.")
    out.append("* The POV-Ray row is a different renderer on the same scene (rad2pov's twin): its error includes "
               "the approximations docs/scenes.md lists (no virtual sources through mirrors, Blinn highlights, "
               "thin glass at normal incidence), not sampling error alone.")
    if sc.name == "room":
        out.append("* Our room is our own model in the spirit of the paper's (its geometry was not published): "
                   "the counts of edges, lights and materials differ, so its times are not comparable in seconds.")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.exit(main(sys.argv))
