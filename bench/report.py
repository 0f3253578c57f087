#!/usr/bin/env python3
"""Turns a study's results folder into summary.csv, perf.csv, resample.csv, COLUMNS.md, plots/
and README.md.

usage: report.py RESULTS_DIR [--reconbench PATH] [--readme README.md]

Reads metrics.csv, quality.csv, timings.csv, table1.csv, profiles.csv, lattice.csv,
precision.csv, run.csv and perf-timings.csv (the performance run of `make bench`) as reconbench
wrote them and writes, atomically (temporary + rename):
  summary.csv  one row per filter (its canonical spec and the label the study gave it): cost
               and every quality measure side by side
  perf.csv     the probe kernels against the baselines, their bound kernels and the
               machine's physical bound
  resample.csv the resampling paths against radius
  COLUMNS.md   every column of every CSV: unit and meaning (`reconbench columns --markdown`)
  plots/       fig4-passband.png, fig6-smoothing-postaliasing.png, fig7-overshoot.png,
               cost-vs-error.png, ns-vs-taps.png, precision-pareto.png, ...
  README.md    Table 1 beside the paper, the answers, the images, the plots, the Pareto front
The headers of the tables it writes come from `reconbench columns` (the one schema, PATH:
default build/reconbench beside this folder). With --readme, the file's generated blocks
(<!-- generated:NAME --> ... <!-- /generated:NAME -->) are rewritten from the run.

Timing rows are compared only within one series (one `reconbench time` run: its rows share
their interleaved rounds); the answers name the series they come from, and candidates whose
95 % intervals overlap are named as ties.
"""
import argparse
import csv
import io
import math
import os
import re
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMERIC = float
HERE = os.path.dirname(os.path.abspath(__file__))
SCHEMA = {}  # {file: [column, ...]} from `reconbench columns`, filled by load_schema


def load_schema(binary):
    """The tables' columns, and COLUMNS.md's text, from the one schema (src/io/columns.c)."""
    out = subprocess.run([binary, "columns"], capture_output=True, text=True, check=True).stdout
    for r in csv.DictReader(io.StringIO(out)):
        SCHEMA.setdefault(r["file"], []).append(r["column"])
    return subprocess.run([binary, "columns", "--markdown"], capture_output=True, text=True,
                          check=True).stdout


def read(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def atomic_write(path, write):
    folder = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp.", dir=folder)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
            write(f)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def save_figure(fig, path):
    folder = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(prefix="plot.tmp.", suffix=".png", dir=folder)
    os.close(fd)
    fig.savefig(tmp, dpi=110, bbox_inches="tight", metadata={"Software": "reconbench report.py"})
    plt.close(fig)
    os.replace(tmp, path)


# The name each filter was given by in the study (the CSVs' label column), by canonical spec:
# tables and plots print it; the canonical spec stays the key rows are joined on. Filled once
# by learn_labels from every table read: the first label seen, but a name (mitchell) wins over
# one that is the spec itself.
LABELS = {}


def learn_labels(*tables):
    for rows in tables:
        for r in rows:
            spec, label = r["filter"], r.get("label") or r["filter"]
            if spec not in LABELS or (LABELS[spec] == spec and ":" not in label):
                LABELS[spec] = label


def shown(spec):
    """What a table or plot prints for a canonical spec: its label."""
    return LABELS.get(spec, spec)


def first_by_filter(rows):
    out = {}
    for r in rows:
        out.setdefault(r["filter"], r)
    return out


def kernel_rows(timings, job):
    """The OpenCL rows of a job (not a baseline's), in file order."""
    return [r for r in timings if r["job"] == job and r["implementation"] == "opencl"]


def main_series(timings, job):
    """The series that timed the job for the most filters (the first of equals): the one set of
    rounds in which the study's filters compare. None when no series times it."""
    cover = {}
    for r in kernel_rows(timings, job):
        cover.setdefault(r["series"], set()).add(r["filter"])
    return max(cover, key=lambda k: len(cover[k]), default=None)


def series_rows(timings, series):
    return [r for r in timings if r["series"] == series]


def timing_of(timings, job):
    """{filter: row} of a job: from its main series, else a filter's first series with it."""
    main = main_series(timings, job)
    out = {r["filter"]: r for r in kernel_rows(timings, job) if r["series"] == main}
    for r in kernel_rows(timings, job):
        out.setdefault(r["filter"], r)
    return out


def summary_rows(metrics, quality, timings, lattice):
    m = first_by_filter(metrics)
    orders = lattice_orders(lattice)
    q = first_by_filter(quality)
    probe, value, render = (timing_of(timings, j) for j in ("probe", "probe-value", "render"))
    names = [f for f in dict.fromkeys(r["filter"] for r in quality) if f != "exact"]
    rows = []
    for f in names:
        row = {"filter": f, "label": shown(f)}
        for k in ("family", "radius", "taps", "order", "smoothing", "postaliasing",
                  "ripple_postaliasing", "overshoot", "ripple_100"):
            row[k] = m.get(f, {}).get(k, "")
        for k in ("rms_error", "max_error", "grad_angle_mean_deg", "grad_angle_p95_deg",
                  "image_rms", "mask_mismatch"):
            row[k] = q.get(f, {}).get(k, "")
        p = probe.get(f, {})
        row["probe_series"] = p.get("series", "")
        for k in ("ns_per_eval", "ns_ci_low", "ns_ci_high"):
            row[f"probe_{k}"] = p.get(k, "")
        for k in ("relative_cost", "relative_ci_low", "relative_ci_high"):
            row[f"probe_{k}"] = p.get(k, "")
        v = value.get(f, {})
        row["probe_value_ns_per_eval"] = v.get("ns_per_eval", "") if v.get("series") == p.get("series") else ""
        r = render.get(f, {})
        row["render_series"] = r.get("series", "")
        row["render_width"], row["render_height"] = r.get("width", ""), r.get("height", "")
        for k, us in (("per_ray", "ns_per_eval"), ("ci_low", "ns_ci_low"), ("ci_high", "ns_ci_high")):
            row[f"render_us_{k}"] = float(r[us]) / 1000 if r.get(us) else ""
        for k in ("relative_cost", "relative_ci_low", "relative_ci_high"):
            row[f"render_{k}"] = r.get(k, "")
        row["lattice_value_order"], row["lattice_gradient_order"] = orders.get(f, ("", ""))
        rows.append(row)
    return rows


# The digits report.py writes of a number it holds as a float (one it computed: a ratio, a unit
# change, a fit; or one it read to compute with, as the baselines' speedups): 12 significant
# (the program's metrics.csv has 12 decimal places), so that the last bits of a library's
# arithmetic (numpy dispatches on the CPU's features) never reach a file; a cell it copies as
# text stays as the program wrote it. Columns that hold fewer digits say so here.
SIGNIFICANT = 12
DECIMALS = {"lattice_value_order": 3, "lattice_gradient_order": 3}  # slopes fitted to 3-5 lattices


def cell(v, decimals=None):
    """A CSV cell: text as it is; a number at SIGNIFICANT digits (or `decimals` places) in its
    shortest text (20, not 20.0); None and NaN as empty (no value)."""
    if isinstance(v, float):
        if math.isnan(v):
            return ""
        v = float(round(v, decimals) if decimals is not None else f"{v:.{SIGNIFICANT}g}") + 0.0
        return str(int(v)) if v.is_integer() and abs(v) < 1e16 else repr(v)
    return "" if v is None else str(v)


def write_rows(path, rows):
    """rows into the table of that file name, its header from the schema."""
    columns = SCHEMA[os.path.basename(path)]

    def write(f):
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        w.writerows([cell(r.get(c, ""), DECIMALS.get(c)) for c in columns] for r in rows)
    atomic_write(path, write)


def probe_ns(timings):
    """{filter: probe (value + gradient) ns a point} of the main probe series: one set of rounds,
    so the costs compare."""
    main = main_series(timings, "probe")
    return {r["filter"]: float(r["ns_per_eval"]) for r in kernel_rows(timings, "probe")
            if r["series"] == main}


def cubic_bc(spec):
    if not spec.startswith("cubic:"):
        return None
    kv = dict(p.split("=") for p in spec[len("cubic:"):].split(","))
    return float(kv["B"]), float(kv["C"])


def plot_fig6(metrics, path):
    fig, ax = plt.subplots(figsize=(7, 5.5))
    mesh = {}
    for r in metrics:
        bc = cubic_bc(r["filter"])
        if bc and all(abs(v * 9 - round(v * 9)) < 1e-9 for v in bc):
            mesh[(round(bc[0] * 9), round(bc[1] * 9))] = (float(r["smoothing"]), float(r["postaliasing"]))
    for i in range(10):
        for line in ([mesh.get((i, j)) for j in range(10)], [mesh.get((j, i)) for j in range(10)]):
            pts = [p for p in line if p]
            if pts:
                ax.plot(*zip(*pts), color="0.6", lw=0.7)
    if mesh:
        ax.plot([], [], color="0.6", lw=0.7, label="cubic B-C mesh (0..1 by 1/9)")
    ws = sorted((float(r["radius"]), float(r["smoothing"]), float(r["postaliasing"]), float(r["ripple_100"]))
                for r in metrics if r["family"] == "wsinc")
    if ws:
        grid = [w for w in ws if abs(w[0] * 50 - round(w[0] * 50)) < 1e-6]
        ax.plot([w[1] for w in grid], [w[2] for w in grid], color="tab:blue", lw=1.2, label="wsinc, r = 2..6")
        for w in ws:
            if w[3] < 1e-9 and abs(w[0] * 50 - round(w[0] * 50)) > 1e-6:
                ax.plot(w[1], w[2], "o", color="tab:blue", ms=4)
                ax.annotate(f"{w[0]:.2f}", (w[1], w[2]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    named = {"tent": ("trilinear", "s", "tab:red"),
             "bspline:n=3,prefilter=yes": ("cubic-prefiltered (cardinal B-spline)", "*", "tab:orange")}
    for r in first_by_filter(metrics).values():
        if r["filter"] in named:
            label, mk, col = named[r["filter"]]
            ax.plot(float(r["smoothing"]), float(r["postaliasing"]), mk, color=col, label=label)
    t1 = [r for r in metrics if r["family"] in ("gauss", "cosbell")]
    for r in first_by_filter(t1).values():
        ax.plot(float(r["smoothing"]), float(r["postaliasing"]), "^", color="tab:green", ms=5)
        ax.annotate(shown(r["filter"]), (float(r["smoothing"]), float(r["postaliasing"])), fontsize=6,
                    xytext=(3, -8), textcoords="offset points")
    if t1:
        ax.plot([], [], "^", color="tab:green", label="Table 1 filters")
    pb = [r for r in metrics if r["family"] == "passband"]
    for r in first_by_filter(pb).values():
        ax.plot(float(r["smoothing"]), float(r["postaliasing"]), "D", color="tab:purple", ms=5)
        ax.annotate(shown(r["filter"]).replace(",offsets=64", ""), (float(r["smoothing"]), float(r["postaliasing"])),
                    fontsize=6, xytext=(3, 3), textcoords="offset points")
    if pb:
        ax.plot([], [], "D", color="tab:purple", label="pass-band optimal")
    ax.set_yscale("log")
    ax.set_xlabel("smoothing S")
    ax.set_ylabel("postaliasing P (log)")
    ax.set_title("Figure 6: smoothing against postaliasing")
    ax.legend(fontsize=8)
    save_figure(fig, path)


MODERN_LABELS = {"bspline:n=3,prefilter=yes": "cubic-prefiltered", "bspline:n=7,prefilter=yes": "cardinal 7",
                 "omoms:n=3": "omoms 3", "omoms:n=5": "omoms 5", "sinc:r=3": "lanczos3",
                 "sinc:r=3,norm=sum": "lanczos3 by sum", "spline:n=36": "spline36",
                 "sinc:r=4,window=box": "sinc r=4, box"}
MODERN_FAMILIES = {"bspline": ("o", "tab:blue"), "omoms": ("*", "tab:red"), "sinc": ("^", "tab:green"),
                   "spline": ("D", "tab:purple")}


def plot_modern(metrics, path):
    """Smoothing against postaliasing for the field's families (issue 16): Figure 6's axes."""
    rows = [r for r in first_by_filter(metrics).values() if r["family"] in MODERN_FAMILIES]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(8, 6))
    for family, (mk, col) in MODERN_FAMILIES.items():
        pts = [r for r in rows if r["family"] == family]
        ax.plot([float(r["smoothing"]) for r in pts], [float(r["postaliasing"]) for r in pts], mk,
                color=col, ms=5, ls="", label=family)
        for r in pts:  # the plain B-splines and a few named ones: the cluster is unreadable
            if r["filter"] in MODERN_LABELS or (family == "bspline" and "prefilter" not in r["filter"]):
                ax.annotate(MODERN_LABELS.get(r["filter"], shown(r["filter"])),
                            (float(r["smoothing"]), float(r["postaliasing"])), fontsize=6,
                            xytext=(3, 2), textcoords="offset points")
    ax.set_yscale("log")
    ax.set_xlabel("smoothing S")
    ax.set_ylabel("postaliasing P (log)")
    ax.set_title("The field's families: smoothing against postaliasing")
    ax.legend(fontsize=8)
    save_figure(fig, path)


def plot_ripple(metrics, path):
    """P against the ripple-weighted P_w for the named filters: which leakage sits near the
    lattice points (the paper's section 8.1)."""
    rows = [r for r in first_by_filter(metrics).values() if r.get("ripple_postaliasing")]
    names = ["tent", "cubic:B=1,C=0", "cubic:B=0,C=0.5", "cubic:B=0.3333333333333333,C=0.3333333333333333",
             "cubic:B=0.5,C=0.85", "cubic:B=0.26,C=0.1", "cubic:B=0,C=1", "wsinc:r=4.78",
             "w3sinc:r=4", "passband:n=5,fm=0.3,offsets=64", "bspline:n=3,prefilter=yes",
             "omoms:n=3", "sinc:r=3", "sinc:r=3,norm=sum", "spline:n=36"]
    pick = [r for n in names for r in rows if r["filter"] == n]
    if not pick:
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    for r in pick:
        p, pw = float(r["postaliasing"]), float(r["ripple_postaliasing"])
        ax.loglog(p, pw, "o", color="tab:red" if r["filter"] == "cubic:B=0.5,C=0.85" else "tab:blue")
        ax.annotate(shown(r["filter"]).replace(",offsets=64", "").replace("0.3333333333333333", "1/3"),
                    (p, pw), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("postaliasing P (log)")
    ax.set_ylabel("ripple-weighted postaliasing P_w (log)")
    ax.set_title("Leakage near the lattice points (P_w) against all leakage (P)")
    save_figure(fig, path)


def plot_fig4(profiles, path):
    """The underlying continuous filters of the pass-band designs (the paper's Figure 4)."""
    curves = {}
    for r in profiles:
        if r["filter"].startswith("passband:"):
            curves.setdefault(r["filter"], []).append((float(r["x"]), float(r["value"])))
    if not curves:
        return
    fig, axes = plt.subplots(1, len(curves), figsize=(5 * len(curves), 3.8), squeeze=False)
    for ax, (name, pts) in zip(axes[0], curves.items()):
        ax.plot(*zip(*pts), color="tab:purple", lw=1)
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_title(shown(name).replace(",offsets=64", ""), fontsize=9)
        ax.set_xlabel("x (samples)")
    axes[0][0].set_ylabel("h(x), per axis")
    fig.suptitle("Figure 4: pass-band-optimal filters, underlying continuous (asymmetric, support [-M, M+1))")
    save_figure(fig, path)


def plot_fig7(metrics, path):
    grid = np.full((10, 10), np.nan)
    for r in metrics:
        bc = cubic_bc(r["filter"])
        if bc and all(abs(v * 9 - round(v * 9)) < 1e-9 for v in bc):
            grid[round(bc[1] * 9), round(bc[0] * 9)] = float(r["overshoot"])
    fig, ax = plt.subplots(figsize=(6, 5))
    im = ax.imshow(grid, origin="lower", extent=(-1 / 18, 1 + 1 / 18, -1 / 18, 1 + 1 / 18), cmap="viridis")
    fig.colorbar(im, label="overshoot O")
    ax.set_xlabel("B")
    ax.set_ylabel("C")
    ax.set_title("Figure 7: overshoot of the cubic filters")
    save_figure(fig, path)


def cost_interval(r):
    """(lower, upper) error-bar lengths of a row's probe cost from its 95 % interval (0, 0 when
    the timings predate the intervals)."""
    c = float(r["probe_ns_per_eval"])
    if not r.get("probe_ns_ci_low"):
        return 0.0, 0.0
    return c - float(r["probe_ns_ci_low"]), float(r["probe_ns_ci_high"]) - c


def plot_cost_error(rows, path):
    _, rows = same_series(rows, "probe")  # one series: costs that compare
    pts = [(float(r["probe_ns_per_eval"]), float(r["rms_error"]), r["label"], cost_interval(r))
           for r in rows if r["probe_ns_per_eval"] and r["rms_error"]]
    fig, ax = plt.subplots(figsize=(7, 5))
    for c, e, f, (lo, hi) in pts:
        ax.errorbar(c, e, xerr=[[lo], [hi]], fmt="o", color="tab:blue", capsize=2)
        ax.annotate(f, (c, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("probe cost, ns per value + gradient (log; bars: 95 % interval of the median)")
    ax.set_ylabel("RMS value error against the true signal")
    ax.set_title("Cost against error")
    save_figure(fig, path)


def radius_sweep(timings):
    """(taps, ns) of the probe for w3sinc at each radius timed: the brute-force path, one
    filter evaluation per tap of the (ceil 2r)^3 cube (rows outside the ball skipped)."""
    sweep = next((r["series"] for r in kernel_rows(timings, "probe") if r["filter"] == "w3sinc:r=1"), None)
    pts = {}
    for r in kernel_rows(timings, "probe"):
        if r["series"] == sweep and r["filter"].startswith("w3sinc:r="):
            radius = float(r["filter"].split("=")[1])
            pts.setdefault(math.ceil(2 * radius) ** 3, float(r["ns_per_eval"]))
    return sorted(pts.items())


def plot_ns_taps(rows, timings, path):
    """Cost against taps; returns the fits of the brute-force radius sweep: the log-log slope,
    and ns = fixed + per tap * taps."""
    study = [(float(r["taps"]), float(r["probe_ns_per_eval"]), cost_interval(r))
             for r in same_series(rows, "probe")[1]
             if r["taps"] and float(r["taps"]) > 0 and r["probe_ns_per_eval"]]
    sweep = radius_sweep(timings)
    fig, ax = plt.subplots(figsize=(6, 5))
    if study:
        taps, ns, bars = zip(*study)
        ax.errorbar(taps, ns, yerr=np.array(bars).T, fmt="o", color="tab:gray", capsize=2,
                    label="study filters (95 % interval)")
        ax.set_xscale("log")
        ax.set_yscale("log")
    slope = None
    if len(sweep) >= 2:
        x, y = np.log(np.array(sweep, dtype=float)).T
        ax.loglog(*zip(*sweep), "s", color="tab:red", label="w3sinc, r = 1 … 7 (brute force)")
        slope, icept = np.polyfit(x, y, 1)
        xs = np.linspace(x.min(), x.max(), 10)
        ax.loglog(np.exp(xs), np.exp(icept + slope * xs), "--", color="tab:red",
                  label=f"fit: slope {slope:.2f}")
        per_tap, fixed = np.polyfit(*np.array(sweep, dtype=float).T, 1)
        slope = {"loglog": slope, "fixed_ns": fixed, "ns_per_tap": per_tap}
    if study or sweep:
        ax.legend()
    ax.set_xlabel("taps (lattice points of the filter's cube)")
    ax.set_ylabel("ns per value + gradient")
    ax.set_title("Cost against taps (probe)")
    save_figure(fig, path)
    return slope


# The sparse-lattice study: fits over lattices whose Nyquist frequency n/4 cycles per unit is
# at least twice the ml signal's highest, f_M = 6 (n >= 48): there the error is the filter's,
# not the signal's band limit. Cost of a render on lattice n: rays march n/step samples deep,
# so cost = n * probe ns (value + gradient).
LATTICE_FIT_MIN_N = 48
LATTICE_TARGETS = [1e-2, 3e-3, 1e-3, 3e-4]


def lattice_by_filter(lattice):
    out = {}
    for r in lattice:
        out.setdefault(r["filter"], []).append(r)
    return out


def lattice_orders(lattice):
    """{filter: (value order, gradient order)}: slopes of log error against log spacing."""
    orders = {}
    for f, rows in lattice_by_filter(lattice).items():
        fit = [r for r in rows if int(r["n"]) >= LATTICE_FIT_MIN_N]
        if len(fit) < 2:
            continue
        h = np.log([float(r["spacing"]) for r in fit])
        orders[f] = tuple(float(np.polyfit(h, np.log([float(r[k]) for r in fit]), 1)[0])
                          for k in ("rms_error", "grad_rms_error"))
    return orders


def lattice_cheapest(lattice, timings):
    """For each target RMS value error, the (filter, n) reaching it at least cost."""
    ns = probe_ns(timings)
    out = []
    for target in LATTICE_TARGETS:
        best = min(((int(r["n"]) * ns[r["filter"]], r) for r in lattice
                    if r["filter"] in ns and float(r["rms_error"]) <= target), default=None,
                   key=lambda c: c[0])
        out.append((target, best))
    return out


def plot_lattice(lattice, timings, path_error, path_cost):
    ns = probe_ns(timings)
    fig, ax = plt.subplots(figsize=(7, 5))
    fig2, ax2 = plt.subplots(figsize=(7, 5))
    colours = plt.cm.tab20(np.linspace(0, 1, 20))
    for i, (f, rows) in enumerate(lattice_by_filter(lattice).items()):
        n = [samples_of(r) ** (1 / 3) for r in rows]  # n on CC; BCC, FCC: as many samples
        e = [float(r["rms_error"]) for r in rows]
        style = {"color": colours[((2 * i) % 20 + (2 * i) // 20) % 20], "marker": "os^"[i % 3], "ms": 3}
        label = shown(f) + ("" if on_cc(rows[0]) else f" ({rows[0]['lattice']})")
        ax.loglog(n, e, "-" if on_cc(rows[0]) else "--", label=label, **style)
        if f in ns:
            ax2.loglog([k * ns[f] for k in n], e, "-", label=shown(f), **style)
    ax.axvline(LATTICE_FIT_MIN_N, color="gray", ls=":", lw=1)
    ax.set_xlabel("(samples)^(1/3): n per axis on CC; BCC and FCC (dashed) at as many samples")
    ax.set_ylabel("RMS value error against the true signal")
    ax.set_title("Sparse lattices: error against n (fits right of the dotted line)")
    ax.legend(fontsize=6)
    ax2.set_xlabel("cost of a render ray: n × probe ns per value + gradient")
    ax2.set_ylabel("RMS value error")
    ax2.set_title("Sparse lattices: error at equal cost")
    ax2.legend(fontsize=6)
    save_figure(fig, path_error)
    save_figure(fig2, path_cost)


# The sparser lattices (issue 28): the lattice families on BCC and FCC beside CC, by samples.
LATTICE_MATCHED = 64000          # ml:n=40's samples: BCC n = 32 (65 536), FCC n = 25 (62 500)
LATTICE_REFERENCE = "bspline:n=3,prefilter=yes"  # the CC cardinal cubic at 40^3


def on_cc(r):
    return r.get("lattice", "cc") in ("", "cc")


def samples_of(r):
    return int(r["samples"]) if r.get("samples") else int(r["n"]) ** 3


def samples_to_reach(rows, target):
    """The samples at which a filter's RMS value error falls to target: log-log interpolation
    between the two studied sizes around it; None beyond them."""
    pts = sorted((samples_of(r), float(r["rms_error"])) for r in rows)
    for (s0, e0), (s1, e1) in zip(pts, pts[1:]):
        if e0 >= target >= e1 and e0 > e1:
            t = math.log(e0 / target) / math.log(e0 / e1)
            return math.exp(math.log(s0) + t * math.log(s1 / s0))
    return None


def lattice_series_by_count(timings):
    """{samples of the CC volume of the series (its tent's ml:n=N, N³): series} of the time
    series whose rows hold lattice families (their volume on bcc or fcc)."""
    ids = {r["series"] for r in timings if "lattice=" in r.get("volume", "") and r["implementation"] == "opencl"}
    out = {}
    for r in timings:
        m = re.match(r"ml:n=(\d+)", r.get("volume", ""))
        if r["series"] in ids and r["filter"] == "tent" and r["implementation"] == "opencl" and m:
            out.setdefault(int(m.group(1)) ** 3, r["series"])
    return dict(sorted(out.items()))


def lattice_series(timings):
    """The lattice series at about LATTICE_MATCHED samples (else the first)."""
    by = lattice_series_by_count(timings)
    return by.get(LATTICE_MATCHED, next(iter(by.values()), None))


def lattice_cost_by_count(timings):
    """Each filter's cost × the CC tent at every sample count that has a lattice series, one
    column a count, with the ties within each count named."""
    by = lattice_series_by_count(timings)
    if len(by) < 2:
        return []
    cells = {}
    for r in timings:
        if r["implementation"] == "opencl" and r["relative_ci_low"] and r["series"] in by.values():
            cells.setdefault((r["label"], r["job"]), {})[r["series"]] = r
    lines = ["", "The same costs at each sample count, one interleaved series a count (each filter on "
             "its own lattice at about that many samples; × the CC tent in the same rounds, 95 % "
             "intervals; a series may take fewer points and rays than another, so its ratios "
             "compare across counts and its ns do not):", "",
             "| filter | job | " + " | ".join(f"{c} samples (series {s})" for c, s in by.items()) + " |",
             "|---|---|" + "---|" * len(by)]
    for (label, job), row in cells.items():
        lines.append(f"| `{label}` | {job} | " + " | ".join(
            f"{float(row[s]['relative_cost']):.2f} ({float(row[s]['relative_ci_low']):.2f}–"
            f"{float(row[s]['relative_ci_high']):.2f})" if s in row else "" for s in by.values()) + " |")
    for count, s in by.items():
        ties = []
        for job in ("probe", "render"):
            mine = [row[s] for (label, j), row in cells.items() if j == job and s in row]
            ties += [f"`{a['label']}` and `{b['label']}` ({job})" for i, a in enumerate(mine)
                     for b in mine[i + 1:] if overlaps(a, b)]
        lines += ["", f"Ties at {count} samples: " + ("; ".join(ties) if ties else "none") + "."]
    return lines


def probe_costs(timings, a, b, b_name):
    """The probe costs of filters a and b (called b_name) in the lattice series (× the CC tent's)
    and whether their 95 % intervals overlap, as text: '' where either is missing."""
    cost = {row["filter"]: row for row in timings
            if row["series"] == lattice_series(timings) and row["job"] == "probe"
            and row["implementation"] == "opencl" and row["relative_ci_low"]}
    if a not in cost or b not in cost:
        return ""
    x, y = cost[a], cost[b]
    tie = overlaps(x, y)
    return (f"; a probe costs {float(x['relative_cost']):.1f} × the CC tent's against {b_name}'s "
            f"{float(y['relative_cost']):.1f} ({'a tie' if tie else 'not a tie'}, series {x['series']})")


def lattice_claims(by, nearest, ref, timings):
    """The literature's claims against these numbers, each from the rows above."""
    if not ref:
        return []
    out = ["", "The literature's claims, on this signal:", ""]
    q = "bcc-quintic:prefilter=yes"
    if q in by:
        need = samples_to_reach(by[q], float(ref["rms_error"]))
        if need is not None:
            share = need / samples_of(ref)
            verdict = "holds" if share <= 0.8 else "does not hold"
            out.append(f"- BCC needs about 30 % fewer samples than CC for the same error (Theußl, "
                       f"Möller & Gröller 2001): {verdict} here. The interpolating quintic box "
                       f"spline needs {share:.2f} of the CC cardinal cubic's samples to match its "
                       f"error at {samples_of(ref)}.")
        e = float(nearest[q]["rms_error"]) / float(ref["rms_error"])
        out.append(f"- The quintic box spline on BCC against the tricubic on CC at equal density "
                   f"(Entezari et al. 2008): its RMS error is {e:.2f} of the cardinal cubic's at "
                   f"{samples_of(nearest[q])} against {samples_of(ref)} samples "
                   f"({'lower' if e < 1 else 'not lower'}).")
    if "bcc-linear" in by and "tent" in nearest:
        e = float(nearest["bcc-linear"]["rms_error"]) / float(nearest["tent"]["rms_error"])
        t = "bcc-trilinear"
        if t in nearest:
            r = float(nearest[t]["rms_error"]) / float(nearest["bcc-linear"]["rms_error"])
            said = probe_costs(timings, t, "bcc-linear", "the linear box spline")
            said = said and (f"{said}; its weight taken at each of its 16 taps here, seven tent "
                             f"products each, not the paper's six trilinear fetches")
            out.append(f"- Trilinear interpolation on BCC against the linear box spline (Domonkos & "
                       f"Csébfalvi 2010: competitive in cost and quality): its RMS error is {r:.2f} "
                       f"of the linear box spline's at {samples_of(nearest[t])} samples{said}. "
                       f"Beside CC's trilinear at equal density the linear box spline's RMS error "
                       f"is {e:.2f} of it.")
        else:
            out.append(f"- Trilinear interpolation on BCC against the linear box spline (Domonkos & "
                       f"Csébfalvi 2010): not measured. Beside CC's trilinear at equal density the "
                       f"linear box spline's RMS error is {e:.2f} of it.")
    c = "bcc-cubic"
    if c in nearest and q in nearest:
        r = float(nearest[c]["rms_error"]) / float(nearest[q]["rms_error"])
        said = probe_costs(timings, c, q, "the quintic")
        out.append(f"- The quasi-interpolating tricubic B-spline on BCC against the interpolating "
                   f"quintic box spline (Csébfalvi 2010: similar or higher image quality): its RMS "
                   f"error is {r:.2f} of the quintic's at {samples_of(nearest[c])} samples"
                   f"{said}. Its prefilter here is the fewest taps that give order 4 (the centre "
                   f"and its 8 nearest), not checked against the paper's.")
    return out


def lattice_front(nearest, timings):
    """At about LATTICE_MATCHED samples, (filter, lattice, samples, cost, cost low, cost high, RMS
    error) of each filter of the lattice series, cheapest first, and those of them on the Pareto
    front across lattices (FRONT_RULE, on the probe cost's 95 % intervals)."""
    series = lattice_series(timings)
    cost = {r["filter"]: r for r in timings if r["series"] == series and r["job"] == "probe"
            and r["implementation"] == "opencl" and r["relative_ci_low"]}
    pts = sorted(((f, nearest[f].get("lattice") or "cc", samples_of(nearest[f]),
                   float(cost[f]["relative_cost"]), float(cost[f]["relative_ci_low"]),
                   float(cost[f]["relative_ci_high"]), float(nearest[f]["rms_error"]))
                  for f in nearest if f in cost), key=lambda p: p[3])
    return pts, on_front(pts, lambda p: p[4:7])


def lattice_front_lines(pts, front, series):
    if not front:
        return []
    lines = ["", f"The Pareto front across lattices at about {LATTICE_MATCHED} samples: RMS value "
             f"error against a probe's cost × the CC tent's (series {series}, 95 % intervals); "
             f"{FRONT_RULE}. The lattice families' kernels weigh every "
             "candidate sample of every coset by the 3D weight, not in the literature's fastest "
             "forms (texture fetches, per-coset trilinear reads), so their costs here bound "
             "those from above.", "",
             "| filter | lattice | samples | probe × tent | RMS error | on the front |",
             "|---|---|---|---|---|---|"]
    for f, lat, n, c, lo, hi, e in pts:
        lines.append(f"| `{shown(f)}` | {lat} | {n} | {c:.1f} ({lo:.1f}–{hi:.1f}) | {e:.3g} | "
                     f"{'yes' if any(p[0] == f for p in front) else ''} |")
    ties = [f"`{shown(a[0])}` and `{shown(b[0])}`" for i, a in enumerate(front) for b in front[i + 1:]
            if a[4] <= b[5] and b[4] <= a[5]]
    lines += ["", "Members of the front whose costs tie (overlapping intervals: which is cheaper is "
              "not measured, so the one with the larger error stays): " +
              ("; ".join(ties) if ties else "none") + ".", "",
              "![lattice-front.png](plots/lattice-front.png)"]
    return lines


def plot_lattice_front(pts, front, path):
    if not pts:
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    for f, lat, n, c, lo, hi, e in pts:
        on_front = any(p[0] == f for p in front)
        ax.errorbar([c], [e], xerr=[[c - lo], [hi - c]], fmt="o" if lat == "cc" else "s",
                    color="tab:red" if on_front else "tab:gray", ms=4, capsize=2)
        ax.annotate(shown(f), (c, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("probe cost × the CC tent's (95 % interval; one interleaved series)")
    ax.set_ylabel(f"RMS value error at about {LATTICE_MATCHED} samples")
    ax.set_title("Across lattices: error against cost (front in red; squares BCC/FCC)")
    save_figure(fig, path)


def lattice_metrics_lines(compared, metrics, by):
    """S, P and the transform's order of each compared filter over its own lattice's Nyquist
    region, from metrics.csv."""
    m = first_by_filter(metrics)
    have = [f for f in compared if f in m]
    if not have:
        return []
    lines = ["", "The paper's metrics of the same filters, each over its own lattice's Nyquist "
             "region (metrics.csv: a cube for CC, a rhombic dodecahedron for BCC, a "
             "truncated octahedron for FCC, the gain's energy inside and outside it relative to "
             "the region's volume, so comparable across lattices); order from the transform:", "",
             "| filter | lattice | smoothing S | postaliasing P | order |", "|---|---|---|---|---|"]
    for f in have:
        r = m[f]
        lines.append(f"| `{shown(f)}` | {by[f][0].get('lattice') or 'cc'} | {float(r['smoothing']):.4f} | "
                     f"{float(r['postaliasing']):.4f} | {r['order']} |")
    return lines


def lattice_compared(lattice):
    """lattice.csv's rows by filter, the filters the lattice section compares (CC's tent,
    B-spline, Catmull-Rom and cardinal cubic, then every lattice family: none without one), and
    each one's row nearest LATTICE_MATCHED samples."""
    by = lattice_by_filter(lattice)
    families = [f for f, rows in by.items() if not on_cc(rows[0])]
    if not families:
        return by, [], {}
    compared = [f for f in ("tent", "bspline:n=3", "cubic:B=0,C=0.5", LATTICE_REFERENCE) if f in by] + families
    return by, compared, {f: min(by[f], key=lambda r: abs(samples_of(r) - LATTICE_MATCHED)) for f in compared}


def lattices_section(lattice, timings, device, metrics):
    """The lattice families on BCC and FCC against CC at matched sample counts: errors near
    64 000 samples, the samples each needs to reach the CC cardinal cubic's error on ml:n=40,
    their metrics, and their costs in one interleaved series."""
    by, compared, nearest = lattice_compared(lattice)
    if not nearest:
        return []
    ref = nearest.get(LATTICE_REFERENCE)
    lines = ["", "## Sparser lattices: BCC and FCC beside CC (lattice.csv)", "",
             "The same ml signal and box sampled on the body-centred (BCC) and face-centred (FCC) "
             "cubic lattices at about the CC lattices' sample counts (`reconbench lattice`: a "
             "lattice family on its own lattice, n per coset the nearest whole (n³/cosets)^⅓), "
             "RMS and largest value error and RMS gradient error at the same seeded points of "
             "|x|,|y|,|z| <= 0.4, and the gradient's mean angle from the true one at seeded points "
             "of the true isosurface there (the shading normal's error). Errors are single "
             "measurements (no interval); the ratios are of these numbers.", "",
             "| filter | lattice | samples | RMS error | max error | gradient RMS error | "
             "gradient angle (mean °) | RMS ÷ CC cardinal cubic's |", "|---|---|---|---|---|---|---|---|"]
    for f in compared:
        r = nearest[f]
        ratio = f"{float(r['rms_error']) / float(ref['rms_error']):.2f}" if ref else ""
        angle = f"{float(r['grad_angle_mean_deg']):.2f}" if r.get("grad_angle_mean_deg") else ""
        lines.append(f"| `{shown(f)}` | {r.get('lattice') or 'cc'} | {samples_of(r)} | "
                     f"{float(r['rms_error']):.3g} | {float(r['max_error']):.3g} | "
                     f"{float(r['grad_rms_error']):.3g} | {angle} | {ratio} |")
    if ref:
        target = float(ref["rms_error"])
        lines += ["", f"Samples each filter needs to reach the CC cardinal cubic's RMS error on "
                  f"{samples_of(ref)} samples ({target:.3g}), interpolated log-log between the "
                  "two studied sizes around it:", "",
                  "| filter | lattice | samples to reach it | ÷ CC's |", "|---|---|---|---|"]
        for f in compared:
            need = samples_to_reach(by[f], target)
            cell = "not within the sizes studied" if need is None else f"{need:.0f}"
            share = "" if need is None else f"{need / samples_of(ref):.2f}"
            lines.append(f"| `{shown(f)}` | {by[f][0].get('lattice') or 'cc'} | {cell} | {share} |")
    lines += lattice_claims(by, nearest, ref, timings)
    pts, front = lattice_front(nearest, timings)
    lines += lattice_front_lines(pts, front, lattice_series(timings))
    lines += lattice_metrics_lines(compared, metrics, by)
    series = lattice_series(timings)
    if series:
        rows = [r for r in timings if r["series"] == series and r["implementation"] == "opencl"]
        lines += ["", f"Cost in one interleaved measurement (series {series}): each filter on its "
                  "own lattice's volume (the `volume` column of timings.csv), relative to the "
                  f"tent on CC in the same rounds, {on(device)}; overlapping 95 % intervals are "
                  "ties.", "",
                  f"| filter | job | volume | ns a point or µs a ray | × tent ({on(device)}) |",
                  "|---|---|---|---|---|"]
        for r in rows:
            per = float(r["ns_per_eval"]) / (1000 if r["job"].startswith("render") else 1)
            lo, hi = r["relative_ci_low"], r["relative_ci_high"]
            rel = f"{float(r['relative_cost']):.2f} ({float(lo):.2f}–{float(hi):.2f})" if lo else r["relative_cost"]
            lines.append(f"| `{r['label']}` | {r['job']} | `{r['volume']}` | {per:.1f} | {rel} |")
        ties = []
        for job in ("probe", "render"):
            mine = [r for r in rows if r["job"] == job and r["relative_ci_low"]]
            for i, a in enumerate(mine):
                for b in mine[i + 1:]:
                    if overlaps(a, b):
                        ties.append(f"`{a['label']}` and `{b['label']}` ({job})")
        lines += ["", "Ties (overlapping intervals): " + ("; ".join(ties) if ties else "none") + "."]
    lines += lattice_cost_by_count(timings)
    return lines


def resample_sweep(timings):
    """{job: [(radius, ns per output sample)]} of the wsinc resample timings."""
    out = {}
    for r in timings:
        if r["job"] in ("resample", "resample-brute") and r["filter"].startswith("wsinc:r="):
            out.setdefault(r["job"], {}).setdefault(float(r["filter"].split("=")[1]),
                                                   float(r["ns_per_eval"]))
    return {job: sorted(v.items()) for job, v in out.items()}


def resample_fits(sweep):
    """Per job: log-log slope of ns against radius, and ns = a + b r^p (p 1 or 3)."""
    fits = {}
    for job, pts in sweep.items():
        if len(pts) < 2:
            continue
        r, ns = np.array(pts, dtype=float).T
        power = 1 if job == "resample" else 3
        b, a = np.polyfit(r ** power, ns, 1)
        fits[job] = {"slope": float(np.polyfit(np.log(r), np.log(ns), 1)[0]), "fixed": float(a),
                     "per": float(b), "power": power}
    return fits


def plot_resample(sweep, fits, path):
    if not sweep:
        return
    fig, ax = plt.subplots(figsize=(6, 5))
    labels = {"resample": "separable, three passes (O(r))", "resample-brute": "brute force (O(r³))"}
    for job, pts in sweep.items():
        slope = f", slope {fits[job]['slope']:.2f}" if job in fits else ""
        ax.loglog(*zip(*pts), "o-", label=labels.get(job, job) + slope)
    ax.set_xlabel("wsinc radius r (samples)")
    ax.set_ylabel("ns per output sample")
    ax.set_title("Resampling 40³ → 79³ against the filter radius")
    ax.legend(fontsize=8)
    save_figure(fig, path)


# the bound kernels of each probe job (reconbench time --job ...): loads are the same for both
BOUND_JOBS = {"probe": ("probe-loads", "probe-arith"),
              "probe-value": ("probe-value-loads", "probe-value-arith")}
# the physical bound's limits: the peak that times each, the count of it a point needs
# (every tap's float loaded at least at the rate of vector loads from the L1 cache; each row of
# taps at least one fresh line, a random load into an array the volume's size)
PHYSICAL = {"loads": ("peak-load-cached", "loads_per_eval"), "rows": ("peak-gather", "rows_per_eval"),
            "stream": ("peak-bandwidth", "bytes_per_eval"), "arithmetic": ("peak-flops", "operations_per_eval")}
# the baselines' implementations (timings' implementation column) -> perf.csv's column prefix
BASELINES = {"openmp": "openmp", "openmp-float": "openmp_float", "scipy": "scipy"}


def baseline_prefix(implementation):
    """perf.csv's column prefix of a baseline's implementation (scipy's name carries its version)."""
    return BASELINES.get("scipy" if implementation.startswith("scipy-") else implementation)


def peak_ns(perf_timings):
    """{peak job: ns per operation} of the machine's microkernels."""
    return {r["job"]: float(r["ns_per_eval"]) for r in perf_timings if r["job"].startswith("peak-")}


def peaks_text(peaks):
    """The machine's peaks as measured, in words (a run before the cached gather has three)."""
    words = {"peak-flops": "{:.1f} G FMA/s", "peak-gather": "{:.2f} G random 4-byte loads/s from an "
             "array the volume's size", "peak-load-cached": "{:.2f} G floats/s in vectors of 16 from 16 "
             "KiB (inside the L1 cache)", "peak-bandwidth": "{:.1f} GB/s streamed"}
    return ", ".join(w.format(1 / peaks[job]) for job, w in words.items() if job in peaks)


def perf_rows(perf_timings):
    """perf.csv: each probe job of the performance run (perf-timings.csv: every entry in the
    same interleaved rounds) on the OpenCL device beside the baselines (how many times faster
    the kernel is: the median of the per-round ratios, with its interval), the bound kernels
    (the slower of loads-only and arithmetic-only; fraction_of_bound its time over the job's)
    and the physical bound: the largest of the point's loads at the peak-load-cached rate, its
    rows of taps at the peak-gather rate, its bytes in and out at the peak-bandwidth rate and its
    operations at the peak-flops rate
    (fraction_of_physical_bound: bound over the job's time)."""
    device = {(r["filter"], r["job"]): r for r in perf_timings if r["implementation"] == "opencl"}
    peaks = peak_ns(perf_timings)
    rows = []
    for (spec, job), r in device.items():
        if job not in BOUND_JOBS:
            continue
        ns = float(r["ns_per_eval"])
        row = {k: r.get(k, "") for k in ("filter", "label", "job", "device", "points", "rounds", "ns_per_eval",
                                         "ns_ci_low", "ns_ci_high", "loads_per_eval", "rows_per_eval",
                                         "bytes_per_eval", "operations_per_eval")}
        for b in perf_timings:
            prefix = baseline_prefix(b["implementation"])
            if prefix and (b["filter"], b["job"]) == (spec, job):
                row.update({f"{prefix}_ns_per_eval": b["ns_per_eval"],
                            f"speedup_vs_{prefix}": float(b["kernel_speedup"]),
                            f"speedup_vs_{prefix}_ci_low": float(b["kernel_speedup_ci_low"]),
                            f"speedup_vs_{prefix}_ci_high": float(b["kernel_speedup_ci_high"])})
        bounds = [device.get((spec, j)) for j in BOUND_JOBS[job]]
        if all(bounds):
            loads, arith = (float(x["ns_per_eval"]) for x in bounds)
            row.update({"loads_bound_ns_per_eval": loads, "arith_bound_ns_per_eval": arith,
                        "binding_bound": "loads" if loads > arith else "arithmetic",
                        "fraction_of_bound": max(loads, arith) / ns})
        if all(p in peaks for p, _ in PHYSICAL.values()):
            limits = {name: float(r[column]) * peaks[p] for name, (p, column) in PHYSICAL.items()}
            binding = max(limits, key=limits.get)
            row.update({"physical_bound_ns_per_eval": limits[binding], "physical_binding": binding,
                        "fraction_of_physical_bound": limits[binding] / ns})
        rows.append(row)
    return rows


def resample_rows(timings):
    """resample.csv: the separable and brute-force resampling rows, with their radius."""
    return [dict(r, radius=float(r["filter"].split("=")[1])) for r in timings
            if r["job"] in ("resample", "resample-brute") and r["filter"].startswith("wsinc:r=")]


# The one front rule of every Pareto table and plot here (docs/method.md): a row leaves the front
# only where another has a lower error at a cost no higher whichever ends of their intervals are
# taken (the other's interval ends at or below where its own begins). Costs whose intervals
# overlap are ties, through which neither leaves it; an exact cost (bits) is an interval of one
# point, so there an equal cost and a lower error suffice.
FRONT_RULE = ("a filter leaves the front only where another has a lower error at a cost no higher "
              "whichever ends of their intervals are taken (the other's interval ends at or below "
              "where its own begins); costs whose intervals overlap are ties, through which neither "
              "leaves it")


def on_front(items, key):
    """The items on the front (FRONT_RULE), in their order; key(item) = (cost low, cost high,
    error)."""
    points = [key(item) for item in items]
    return [item for item, (lo, hi, e) in zip(items, points)
            if not any(e2 < e and hi2 <= lo for _, hi2, e2 in points)]


def pareto_front(rows, cost, interval=None, name=lambda r: shown(r["filter"])):
    """(cost, RMS error, name(row)) of every row with both (and the interval's cells), cheapest
    first (then the more accurate, then the earlier row), and those on the front: the cost's
    interval from the columns (low, high) of `interval`, or none (an exact cost)."""
    def bounds(r):
        return (float(r[interval[0]]), float(r[interval[1]])) if interval else (float(r[cost]),) * 2
    have = sorted((float(r[cost]), float(r["rms_error"]), i) for i, r in enumerate(rows)
                  if r[cost] and r["rms_error"] and all(r[k] for k in interval or ()))
    front = on_front(have, lambda h: bounds(rows[h[2]]) + (h[1],))
    return [(c, e, name(rows[i])) for c, e, i in have], [(c, e, name(rows[i])) for c, e, i in front]


PROBE_INTERVAL = ("probe_relative_ci_low", "probe_relative_ci_high")


def same_series(rows, prefix):
    """The summary rows timed in the series most of them share for `prefix` (probe, render):
    the ones whose costs compare. (series, rows)."""
    counts = {}
    for r in rows:
        if r[f"{prefix}_series"]:
            counts[r[f"{prefix}_series"]] = counts.get(r[f"{prefix}_series"], 0) + 1
    series = max(counts, key=counts.get, default=None)
    return series, [r for r in rows if series and r[f"{prefix}_series"] == series]


def pareto(rows):
    """The front of probe cost (× tent, one series) against RMS value error: [(row)]."""
    _, timed = same_series(rows, "probe")
    return [r for _, _, r in pareto_front(timed, "probe_relative_cost", PROBE_INTERVAL, name=lambda r: r)[1]]


def overlaps(a, b, prefix=""):
    """Whether two rows' 95 % intervals of `prefix`_relative_cost (timings.csv's own
    relative_cost without a prefix) overlap: a tie."""
    key = f"{prefix}_" if prefix else ""
    lo, hi = f"{key}relative_ci_low", f"{key}relative_ci_high"
    if not all(r[k] for r in (a, b) for k in (lo, hi)):
        return False
    return float(a[lo]) <= float(b[hi]) and float(b[lo]) <= float(a[hi])


VALUE_TARGETS = (0.03, 0.01, 0.003, 0.001)  # RMS value error against the true signal
ANGLE_TARGETS = (30, 20, 15, 10)            # mean gradient angle, degrees
TAP_CLASSES = (8, 64, 216, 1000)            # samples a reconstruction reads


def num(v):
    return float(v) if v not in ("", None) else math.nan


def cheapest(rows, key, target, prefix):
    """The rows whose key is at most target, timed in `prefix`'s one series, of least relative
    cost: [the cheapest, then those whose intervals overlap it (ties), cheaper medians first],
    or []."""
    _, timed = same_series(rows, prefix)
    cost = f"{prefix}_relative_cost"
    ok = sorted((r for r in timed if num(r[key]) <= target and not math.isnan(num(r[cost]))),
                key=lambda r: num(r[cost]))
    return ok[:1] + [r for r in ok[1:] if overlaps(ok[0], r, prefix)]


def named(rows, extra=""):
    """The answer's cell: the cheapest, and its ties named as such."""
    if not rows:
        return "none timed reaches it"
    text = f"`{rows[0]['label']}`{extra}"
    if len(rows) > 1:
        text += " (tie: " + ", ".join(f"`{r['label']}`" for r in rows[1:]) + ")"
    return text


def relative_text(r, prefix, digits=".2f"):
    """× tent with its 95 % interval."""
    c, lo, hi = (r[f"{prefix}_{k}"] for k in ("relative_cost", "relative_ci_low", "relative_ci_high"))
    if not c:
        return ""
    return f"{float(c):{digits}} ({float(lo):{digits}}–{float(hi):{digits}})" if lo else f"{float(c):{digits}}"


GRADIENT_JOBS = {"exact": "probe", "central": "probe-central", "lattice": "probe-lattice"}


def gradient_table(quality):
    """{filter: {gradient mode: mean angle}} for the filters measured with more than one mode."""
    by = {}
    for r in quality:
        if not math.isnan(num(r["grad_angle_mean_deg"])):  # a zero gradient has no angle
            by.setdefault(r["filter"], {})[r.get("gradient") or "exact"] = num(r["grad_angle_mean_deg"])
    return {f: m for f, m in by.items() if len(m) > 1}


def series_condition(rows, timings, prefix):
    """Where one series' costs were measured: its study line, filters, size, volume, rounds."""
    series, timed = same_series(rows, prefix)
    if series is None:
        return f"no {prefix} timed"
    job = "probe" if prefix == "probe" else "render"
    one = next(r for r in kernel_rows(timings, job) if r["series"] == series)
    size = f"{one['points']} points" if job == "probe" else f"{one['width']}×{one['height']} renders"
    return (f"{prefix} costs from series {series} (`time` line {series} of the study): "
            f"{len(timed)} filters in the same {one['rounds']} rounds, {size} of `{one['volume']}`, "
            f"relative to the tent timed with them")


def on(device):
    """The machine a ratio was measured on, for its column's header: costs' ratios move with the
    machine (issue 27), so none is printed without it."""
    return f"on {device}"


def which_filter(rows, quality, timings, device):
    """The "Which filter should I use?" section, computed from summary.csv and quality.csv."""
    lines = ["", "## Which filter should I use?", "",
             f"Computed by `bench/report.py` from summary.csv, on {device}. The cheapest filter "
             "meeting each target among those timed in one series (so their costs compare): "
             f"{series_condition(rows, timings, 'probe')}; {series_condition(rows, timings, 'render')}. "
             "Cost: the median over the rounds of the filter's time over the tent's in the same "
             "round (× tent), with its 95 % interval; filters whose intervals overlap the "
             "cheapest's are ties and are named beside it, cheaper medians first. Errors against "
             "the true signal (quality.csv: `ml` 40³, exact gradients, f32 samples). \"none timed "
             "reaches it\": no filter timed in that series meets the target.", "",
             f"| target | cheapest by probe | probe × tent (95 %, {on(device)}) | cheapest by render | "
             f"render × tent (95 %, {on(device)}) | render µs a ray |",
             "|---|---|---|---|---|---|"]
    for key, targets, unit in (("rms_error", VALUE_TARGETS, "RMS value error ≤ "),
                               ("grad_angle_mean_deg", ANGLE_TARGETS, "mean gradient angle ≤ ")):
        for t in targets:
            p = cheapest(rows, key, t, "probe")
            q = cheapest(rows, key, t, "render")
            us = format(float(q[0]["render_us_per_ray"]), ".2f") if q else ""
            lines.append(f"| {unit}{t:g}{'°' if key != 'rms_error' else ''} | {named(p)} | "
                         f"{relative_text(p[0], 'probe') if p else ''} | {named(q)} | "
                         f"{relative_text(q[0], 'render') if q else ''} | {us} |")
    lines += ["", "The most accurate filter of each cost class (samples read per reconstruction, "
              "the kernel's taps; cost within a class aside):", "",
              "| taps ≤ | least RMS value error | RMS | least gradient angle | mean ° |", "|---|---|---|---|---|"]
    for limit in TAP_CLASSES:
        inside = [r for r in rows if num(r["taps"]) <= limit]
        v = min((r for r in inside if not math.isnan(num(r["rms_error"]))),
                key=lambda r: num(r["rms_error"]), default=None)
        g = min((r for r in inside if not math.isnan(num(r["grad_angle_mean_deg"]))),
                key=lambda r: num(r["grad_angle_mean_deg"]), default=None)
        lines.append(f"| {limit} | {named([v] if v else [])} | {format(num(v['rms_error']), '.4g') if v else ''} | "
                     f"{named([g] if g else [])} | {format(num(g['grad_angle_mean_deg']), '.1f') if g else ''} |")
    lines += gradient_section(quality, timings, device)
    lines += ["", "![Pareto front](plots/pareto.png)"]
    return lines


def gradient_section(quality, timings, device):
    """Which gradient to compute: each method's mean angle, and its probe cost relative to the
    exact gradient's in the same series (the line that ran probe-central and probe-lattice)."""
    grads = gradient_table(quality)
    series = main_series(timings, "probe-central")
    if not grads:
        return []
    ns = {(r["filter"], r["job"]): float(r["ns_per_eval"]) for r in series_rows(timings, series)
          if r["implementation"] == "opencl"}
    modes = ("exact", "central", "lattice")
    lines = ["", "Which gradient should I compute? Mean angle (°) to the true gradient on the "
             "isosurface, by method (`--gradient`): exact (the filter's derivative), central "
             "differences of the reconstruction at ±½ sample, reconstructed central differences of "
             "the samples. Beside it each method's probe cost (value + gradient) over the exact "
             f"gradient's, in the same rounds (series {series}: `--job probe`, `probe-central`, "
             "`probe-lattice`), and the most accurate method, which the cost does not enter.", "",
             "| filter | exact ° | central ° | lattice ° | most accurate | central ÷ exact cost "
             f"({on(device)}) | lattice ÷ exact cost ({on(device)}) |",
             "|---|---|---|---|---|---|---|"]
    for f, m in grads.items():
        best = min(m, key=m.get)
        exact = ns.get((f, "probe"))
        ratio = [f"{ns[(f, GRADIENT_JOBS[k])] / exact:.2f}" if exact and (f, GRADIENT_JOBS[k]) in ns else ""
                 for k in ("central", "lattice")]
        lines.append(f"| `{shown(f)}` | " + " | ".join(f"{m[k]:.1f}" if k in m else "" for k in modes) +
                     f" | {best} | " + " | ".join(ratio) + " |")
    return lines


def plot_pareto(rows, path):
    """Probe cost (× tent, one series) against RMS value error, every filter timed in it, the
    Pareto front named (the README's table lists the same members)."""
    _, timed = same_series(rows, "probe")
    pts, front = pareto_front(timed, "probe_relative_cost", PROBE_INTERVAL)
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=10, color="0.6", label="every filter")
    ax.plot([p[0] for p in front], [p[1] for p in front], "o", color="tab:red",
            label="the Pareto front (costs whose 95 % intervals overlap are ties)")
    for c, e, f in front:
        ax.annotate(f, (c, e), fontsize=7, xytext=(4, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("probe cost (value + gradient), × tent in the same rounds (log)")
    ax.set_ylabel("RMS value error against the true signal (log)")
    ax.set_title("Cost against error: the filters on the front")
    ax.legend(fontsize=8)
    save_figure(fig, path)


# The precision study (precision.csv): the stored size of the lattice's samples, total bits =
# bits a sample x n^3, against the errors. The front is the rule of `reconbench precision
# --images`, whose images of it are images/precision/precision-FILTER-nN-STORAGE.png.
PRECISION_BUDGETS = (1e5, 1e6, 1e7)      # total bits
PRECISION_TARGETS = (0.03, 0.01, 0.003)  # RMS value error


def file_word(text):
    return re.sub(r"[^A-Za-z0-9._]", "-", text)


def precision_image(r):
    return f"precision-{file_word(r['filter'])}-n{r['n']}-{file_word(r['storage'])}.png"


def storage_kind(storage):
    return storage.split("=")[0]


def plot_precision(precision, path):
    """RMS value error against total bits: every row by storage kind, the front joined."""
    pts, front = pareto_front(precision, "total_bits", name=lambda r: r)
    fig, ax = plt.subplots(figsize=(8, 6))
    kinds = sorted({storage_kind(r["storage"]) for r in precision})
    for k, kind in enumerate(kinds):
        mine = [p for p in pts if storage_kind(p[2]["storage"]) == kind]
        ax.scatter([p[0] for p in mine], [p[1] for p in mine], s=8, marker="os^vD<>"[k % 7],
                   color=plt.cm.tab10(k % 10), label=kind, alpha=0.7)
    ax.plot([p[0] for p in front], [p[1] for p in front], "-", color="black", lw=1,
            label="Pareto front")
    for c, e, r in front[::max(1, len(front) // 10)]:
        ax.annotate(f"{shown(r['filter'])} n={r['n']} {r['storage']}", (c, e), fontsize=6,
                    xytext=(4, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("total bits of the lattice's samples (bits a sample × n³, log)")
    ax.set_ylabel("RMS value error against the true signal (log)")
    ax.set_title("Storage, lattice and filter: error against bits")
    ax.legend(fontsize=7)
    save_figure(fig, path)


def precision_row(r, extra=""):
    return (f"`{shown(r['filter'])}` | {r['n']} | {r['storage']} | {float(r['bits_per_sample']):.3g} | "
            f"{float(r['total_bits']):.3g} | {float(r['rms_error']):.3g} | "
            f"{float(r['grad_angle_mean_deg']):.1f}{extra}")


def precision_section(results, precision, timings):
    """results/README's answers from precision.csv: the best for a budget of bits, the cheapest
    for a target error (in bits, and in render cost n x probe ns), the front with its images."""
    ns = probe_ns(timings)
    sizes = sorted({int(r["n"]) for r in precision})
    lines = ["", "## Precision and compression against lattice and filter (precision.csv)", "",
             f"The ml signal on lattices n = {', '.join(map(str, sizes))}, its samples stored as "
             f"{', '.join(dict.fromkeys(r['storage'] for r in precision))} and decoded, "
             "then reconstructed by each filter; errors at seeded points of |x|,|y|,|z| <= 0.4 "
             "(angles on the true isosurface there). Bits a sample are measured from the encoder's "
             "output; the samples are decoded to float before the kernels run, so a probe costs the "
             "same for every storage.", "",
             "Most accurate for a budget of total bits, and the most accurate with f32 samples:", "",
             "| budget (bits) | filter | n | storage | bits/sample | total bits | RMS error | mean angle ° | best f32 row (filter, n, RMS) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for budget in PRECISION_BUDGETS:
        ok = [r for r in precision if float(r["total_bits"]) <= budget]
        best = min(ok, key=lambda r: float(r["rms_error"]), default=None)
        f32 = min((r for r in ok if r["storage"] == "f32"), key=lambda r: float(r["rms_error"]),
                  default=None)
        if best is None:
            lines.append(f"| {budget:.0e} | none fits | | | | | | | |")
            continue
        alt = f"`{shown(f32['filter'])}`, {f32['n']}, {float(f32['rms_error']):.3g}" if f32 else "none fits"
        lines.append(f"| {budget:.0e} | {precision_row(best)} | {alt} |")
    lines += ["", "Cheapest for a target RMS value error, in bits and in render cost (n × probe ns "
              f"of the filter on the 40³ lattice, series {main_series(timings, 'probe')} of "
              "timings.csv; the samples are decoded to float first, so storage does not enter "
              "it):", "",
              "| target | by bits: filter | n | storage | bits/sample | total bits | RMS error | mean angle ° | by cost: (filter, n, storage, n × ns) |",
              "|---|---|---|---|---|---|---|---|---|"]
    for target in PRECISION_TARGETS:
        ok = [r for r in precision if float(r["rms_error"]) <= target]
        by_bits = min(ok, key=lambda r: (float(r["total_bits"]), float(r["rms_error"])), default=None)
        costed = [r for r in ok if r["filter"] in ns]
        by_cost = min(costed, key=lambda r: (int(r["n"]) * ns[r["filter"]], float(r["total_bits"])),
                      default=None)
        if by_bits is None:
            lines.append(f"| {target:g} | none reaches it | | | | | | | |")
            continue
        cost = (f"`{shown(by_cost['filter'])}`, {by_cost['n']}, {by_cost['storage']}, "
                f"{int(by_cost['n']) * ns[by_cost['filter']]:.0f}" if by_cost else "no timing")
        lines.append(f"| {target:g} | {precision_row(by_bits)} | {cost} |")
    _, front = pareto_front(precision, "total_bits", name=lambda r: r)
    folder = os.path.join(results, "images", "precision")
    lines += ["", f"The Pareto front of (total bits, RMS error): {len(front)} rows, each rendered "
              "(256×256) by `reconbench precision --images`:", "",
              "| filter | n | storage | bits/sample | total bits | RMS error | mean angle ° | image |",
              "|---|---|---|---|---|---|---|---|"]
    for _, _, r in front:
        name = precision_image(r)
        link = f"[image](images/precision/{name})" if os.path.exists(os.path.join(folder, name)) else "–"
        lines.append(f"| {precision_row(r, ' | ' + link)} |")
    lines += ["", "Every row against its total bits: plots/precision-pareto.png."]
    return lines


def series_with(timings, filter_name, job):
    """The rows of the first series that timed filter_name's job (one set of interleaved
    rounds), or []."""
    series = next((r["series"] for r in timings if (r["filter"], r["job"]) == (filter_name, job)), None)
    return series_rows(timings, series) if series else []


TEXTURE_FAMILIES = (("tent", "tent"), ("bspline:n=3", "cubic B-spline"),
                    ("bspline:n=3,prefilter=yes", "cardinal cubic"))
WEIGHT_SUFFIXES = (("exact", ""), ("8bit", "weights=8bit"), ("texture", "weights=texture"))


def with_weights(spec, suffix):
    return spec if not suffix else (f"{spec}:{suffix}" if ":" not in spec else f"{spec},{suffix}")


def texture_summary(q, cost):
    """One paragraph from the table's numbers: what the 8-bit weights change in the error, what
    the device's texture unit costs against the software filter in the same rounds."""
    out = []
    for spec, title in TEXTURE_FAMILIES:
        exact, eight = q.get(spec), q.get(with_weights(spec, "weights=8bit"))
        p_exact, p_tex = cost.get((spec, "probe")), cost.get((with_weights(spec, "weights=texture"), "probe"))
        parts = []
        if exact and eight:
            parts.append(f"8-bit weights change its RMS value error by "
                         f"{float(eight['rms_error']) - float(exact['rms_error']):+.2g} and its maximum "
                         f"by {float(eight['max_error']) - float(exact['max_error']):+.2g}")
        if p_exact and p_tex:
            parts.append(f"this device's texture unit takes {float(p_tex['ns_per_eval']) / float(p_exact['ns_per_eval']):.1f}× "
                         f"the software probe's time")
        if parts:
            out.append(f"{title}: " + "; ".join(parts))
    return ["", "From the table: " + ". ".join(out) + "."] if out else []


def texture_section(quality, lattice, timings, device):
    """What the texture unit costs in error and saves in time: quality.csv (exact gradient, f32),
    lattice.csv at its finest n, and the texture line's interleaved probe and render rounds."""
    q = {r["filter"]: r for r in quality if r["gradient"] == "exact" and r["storage"] == "f32"}
    finest = {}
    for r in lattice:
        if r["storage"] == "f32" and int(r["n"]) >= int(finest.get(r["filter"], {"n": 0})["n"]):
            finest[r["filter"]] = r
    cost, series = {}, []  # each job's column from the one series that timed the texture unit's
    for job in ("probe", "render"):
        block = series_with(timings, "tent:weights=texture", job)
        cost.update({(r["filter"], r["job"]): r for r in block
                     if r["implementation"] == "opencl" and r["job"] == job})
        series += [f"{job}: series {block[0]['series']}"] if block else []
    if with_weights("tent", "weights=texture") not in q:
        return []
    lines = ["", "## The GPU's texture unit: what it costs in error and saves in time", "",
             "`weights=8bit` emulates the texture unit's linear fetches (fractions in 9-bit fixed "
             "point with 8 fractional bits, rounded to 1/256; the cubic as Sigg & Hadwiger's 8 "
             "fetches); `weights=texture` has this device's own texture unit do them (an image3d_t "
             "with linear filtering). Errors from quality.csv (exact gradient, f32 samples) and "
             "lattice.csv (its finest lattice); each cost column from one series (one `time` line, its "
             f"interleaved rounds; {', '.join(series)}): × tent with the 95 % interval.", "",
             "| filter | weights | RMS value error | max value error | mean angle ° | image RMS | "
             f"lattice RMS (n) | probe ns | probe × tent ({on(device)}) | render µs a ray |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for spec, title in TEXTURE_FAMILIES:
        for mode, suffix in WEIGHT_SUFFIXES:
            f = with_weights(spec, suffix)
            r = q.get(f)
            if r is None:
                continue
            lat = finest.get(f)
            lat_text = f"{float(lat['rms_error']):.3g} ({lat['n']})" if lat else "–"
            p, rd = cost.get((f, "probe")), cost.get((f, "render"))
            rel = (f"{float(p['relative_cost']):.2f} ({float(p['relative_ci_low']):.2f}–"
                   f"{float(p['relative_ci_high']):.2f})" if p and p["relative_cost"] not in ("", "tent") else
                   ("1" if p else "–"))
            probe = f"{float(p['ns_per_eval']):.1f} | {rel}" if p else "– | –"
            render = f"{float(rd['ns_per_eval']) / 1000:.2f}" if rd else "–"
            lines.append(f"| {title} | {mode} | {float(r['rms_error']):.5g} | {float(r['max_error']):.5g} | "
                         f"{float(r['grad_angle_mean_deg']):.2f} | {float(r['image_rms']):.2f} | {lat_text} | "
                         f"{probe} | {render} |")
    lines += texture_summary(q, cost)
    block = next((series_with(timings, r["filter"], "probe-u8") for r in timings
                  if r["job"] == "probe-u8"), [])
    if block:
        ns = {(r["filter"], r["job"]): float(r["ns_per_eval"]) for r in block}
        lines += ["", "Samples read by the device in their stored type (`time --job probe-u16`, "
                  "`probe-u8`), ns a point, each beside the float probe of the same rounds "
                  f"(series {block[0]['series']}, on `{block[0]['volume']}`; ratios of medians):", "",
                  f"| filter | f32 ns | u16 ns | u8 ns | u16 / f32 ({on(device)}) | u8 / f32 ({on(device)}) |",
                  "|---|---|---|---|---|---|"]
        for f in dict.fromkeys(r["filter"] for r in block if r["job"] == "probe-u8"):
            a, b, c = ns.get((f, "probe")), ns.get((f, "probe-u16")), ns.get((f, "probe-u8"))
            if a and c:
                u16 = f"{b:.1f} | " if b else "– | "
                lines.append(f"| `{shown(f)}` | {a:.1f} | {u16}{c:.1f} | "
                             f"{f'{b / a:.2f}' if b else '–'} | {c / a:.2f} |")
    return lines


def provenance(run):
    """Where the results came from, in one line (results/README.md and README.md's block)."""
    meta = {r["key"]: r["value"] for r in run}
    # cpu and budget_s: runs before issue 27 did not record them
    cpu = f", CPU {meta['cpu']}" if meta.get("cpu") else ""
    wall = f" The study took {float(meta['wall_s']) / 60:.1f} min" if meta.get("wall_s") else ""
    if wall and meta.get("budget_s"):
        wall += f" of a {float(meta['budget_s']) / 60:.1f} min budget"
    return (f"Measured by `reconbench bench {meta.get('study', '?')}` on {meta.get('device', '?')} ({meta.get('platform', '?')} "
            f"{meta.get('driver', '')}{cpu}), {meta.get('date', '?')}, at commit "
            f"{meta.get('git_commit', '?')[:12]}.{wall}{'.' if wall else ''}")


def scope(run):
    meta = {r["key"]: r["value"] for r in run}
    return ["", "## What these results cover", "",
            "One signal: the Marschner–Lobb test signal sampled on a 40³ lattice (`ml`, the "
            "paper's section 6.1), unless a table says otherwise (the lattice and precision "
            "studies vary n; the stored-type timings use a 200³ volume). One device: "
            f"{meta.get('device', '?')}. What holds elsewhere: the metrics (smoothing, "
            "postaliasing, overshoot, ripple, approximation order) are properties of the filter "
            "alone, computed from its transform; the errors against the truth are this signal's "
            "(other data will rank filters differently where it has other frequencies). What "
            "does not: the costs are this device's and this implementation's; ratios between "
            "filters move with the machine, and only rows of one series (one `time` line, its "
            "interleaved rounds) are compared here."]


def readme(results, run, table1, rows, front, slope, perf, lattice, timings, peaks, quality,
           precision, metrics):
    meta = {r["key"]: r["value"] for r in run}
    device = meta.get("device", "this device")
    lines = ["# reconbench results", "",
             "Generated by `bench/report.py` from the CSVs of this folder (`make bench`); the "
             "columns are described in [COLUMNS.md](COLUMNS.md). " + provenance(run) +
             " Timings are noisy (shared machine): compare them only as ratios within one series.", "",
             "| key | value |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in meta.items()]
    lines += scope(run)
    lines += ["", "## Table 1 of the paper beside ours", "",
              "| filter | S paper | S ours | P paper | P ours | agrees to printed digits |",
              "|---|---|---|---|---|---|"]
    for r in table1:
        lines.append(f"| `{shown(r['filter'])}` | {r['smoothing_paper']} | {float(r['smoothing']):.4f} | "
                     f"{r['postaliasing_paper']} | {float(r['postaliasing']):.6f} | {r['agrees_to_printed_digits']} |")
    lines += which_filter(rows, quality, timings, device)
    series, _ = same_series(rows, "probe")
    lines += ["", "## The Pareto front of cost against error", "",
              f"The filters on the front of probe cost (× tent, series {series}, 95 % intervals) "
              f"against RMS value error: {FRONT_RULE}. All {len(front)} members, cheaper medians "
              "first, as in plots/pareto.png.", "",
              f"| filter | probe × tent (95 %, {on(device)}) | probe ns | RMS value error |", "|---|---|---|---|"]
    lines += [f"| `{r['label']}` | {relative_text(r, 'probe')} | {float(r['probe_ns_per_eval']):.1f} | "
              f"{float(r['rms_error']):.4g} |" for r in front]
    lines += ["", "## Summary (summary.csv)", "",
              "Probe cost: median ns per value + gradient with its 95 % interval, and relative to the "
              "tent timed in the same rounds (median of per-round ratios, with its interval); render "
              "cost: µs a ray and × tent likewise. The series column names the `time` line (compare "
              "costs only within one). L: the approximation order from the transform. An empty "
              "cell: no value (not measured, or not defined: a zero gradient has no angle).", "",
              "| filter | taps | S | P | P_w | O | L | RMS error | grad angle mean ° | image RMS | probe ns | "
              f"probe ns 95 % | probe × tent ({on(device)}) | series | render µs a ray | "
              f"render × tent ({on(device)}) | series |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def fmt(v, spec):
        return format(float(v), spec) if v not in ("", None) else ""

    def span(lo, hi, spec):
        return f"{fmt(lo, spec)}–{fmt(hi, spec)}" if lo not in ("", None) else ""

    for r in rows:
        lines.append(f"| `{r['label']}` | {r['taps']} | {fmt(r['smoothing'], '.4f')} | {fmt(r['postaliasing'], '.3g')} | "
                     f"{fmt(r['ripple_postaliasing'], '.3g')} | "
                     f"{fmt(r['overshoot'], '.4f')} | {fmt(r['order'], '.0f')} | {fmt(r['rms_error'], '.4f')} | {fmt(r['grad_angle_mean_deg'], '.1f')} | "
                     f"{fmt(r['image_rms'], '.1f')} | {fmt(r['probe_ns_per_eval'], '.1f')} | "
                     f"{span(r['probe_ns_ci_low'], r['probe_ns_ci_high'], '.1f')} | "
                     f"{relative_text(r, 'probe', '.3f')} | {r['probe_series']} | "
                     f"{fmt(r['render_us_per_ray'], '.2f')} | {relative_text(r, 'render')} | {r['render_series']} |")
    if lattice:
        orders = lattice_orders(lattice)
        lines += ["", "## Sparse lattices (lattice.csv)", "",
                  f"The ml signal sampled with n = 20 … 80 per axis in the same box; RMS errors at "
                  f"seeded points of |x|,|y|,|z| <= 0.4. Order of accuracy: slope of log error "
                  f"against log spacing for n >= {LATTICE_FIT_MIN_N} (Nyquist at least twice the "
                  f"signal's f_M = 6). Beside it the approximation order from the transform "
                  f"(metrics.csv `order`) and whether the fit is within 0.3 of it.", "",
                  "| filter | value order | transform order | within 0.3 | gradient order | RMS error n=20 | n=40 | n=80 |",
                  "|---|---|---|---|---|---|---|---|"]
        transform = {r["filter"]: num(r["order"]) for r in rows}
        for f, fitted in lattice_by_filter([r for r in lattice if on_cc(r)]).items():
            at = {int(r["n"]): float(r["rms_error"]) for r in fitted}
            o = orders.get(f, (float("nan"),) * 2)
            t = transform.get(f, math.nan)
            agrees = "" if math.isnan(t) else ("yes" if abs(o[0] - t) <= 0.3 else "no")
            lines.append(f"| `{shown(f)}` | {o[0]:.2f} | {'' if math.isnan(t) else f'{t:.0f}'} | {agrees} | {o[1]:.2f} | " +
                         " | ".join(f"{at[n]:.3g}" if n in at else "–" for n in (20, 40, 80)) + " |")
        lines += ["", "Cheapest (filter, lattice) for a target RMS value error, cost = n × probe ns "
                  f"of the filter on the 40³ lattice (series {main_series(timings, 'probe')}; a ray "
                  "marches n/step samples; filters not timed in that series are left out):", "",
                  "| target | filter | n | RMS error | cost (n × ns) |", "|---|---|---|---|---|"]
        for target, best in lattice_cheapest(lattice, timings):
            if best is None:
                lines.append(f"| {target:g} | none reaches it | | | |")
            else:
                c, r = best
                lines.append(f"| {target:g} | `{shown(r['filter'])}` | {r['n']} | {float(r['rms_error']):.3g} | {c:.0f} |")
    lines += lattices_section(lattice, timings, device, metrics)
    if precision:
        lines += precision_section(results, precision, timings)
    lines += texture_section(quality, lattice, timings, device)
    sweep = resample_sweep(timings)
    fits = resample_fits(sweep)
    if len(fits) == 2:
        sep, brute = dict(sweep["resample"]), dict(sweep["resample-brute"])
        wins = [r for r in sorted(sep) if r in brute and sep[r] < brute[r]]
        lines += ["", "## Separable resampling against brute force (resample.csv)", "",
                  "The ml volume resampled onto a lattice twice as fine (40³ → 79³) with wsinc of radius "
                  "1 to 7: three passes of 2r taps (weights made once per output position) against the 3D "
                  "filter at every output point, both in double on the device, equal within 1e-6 "
                  "(tests/test_resample.c).", "",
                  f"| radius | separable ns/sample | brute force ns/sample | ratio ({on(device)}) |", "|---|---|---|---|"]
        lines += [f"| {r:g} | {sep[r]:.1f} | {brute[r]:.1f} | {brute[r] / sep[r]:.1f}× |"
                  for r in sorted(sep) if r in brute]
        s, b = fits["resample"], fits["resample-brute"]
        lines += ["", f"Log-log slopes against radius: separable {s['slope']:.2f}, brute force "
                  f"{b['slope']:.2f}. As lines: separable {s['fixed']:.1f} ns + {s['per']:.2f} ns × r, "
                  f"brute force {b['fixed']:.1f} ns + {b['per']:.2f} ns × r³. The O(r) path is faster "
                  + (f"from r = {wins[0]:g} on." if wins else "at no radius measured.")]
    if perf and peaks and any(p["job"] in BOUND_JOBS for p in perf):
        def perf_cell(p, key, spec, suffix=""):
            return format(float(p[key]), spec) + suffix if p.get(key, "") != "" else "–"

        def speedup(p, prefix):
            if p.get(f"speedup_vs_{prefix}", "") == "":
                return "–"
            return (f"{p[f'speedup_vs_{prefix}']:.2f} ({p[f'speedup_vs_{prefix}_ci_low']:.2f}–"
                    f"{p[f'speedup_vs_{prefix}_ci_high']:.2f})")
        probes = [p for p in perf if p["job"] in BOUND_JOBS]
        lines += ["", "## The OpenCL kernels against native baselines and the machine's limits (perf.csv)", "",
                  "One run of `reconbench time` (perf-timings.csv) with every entry in the same "
                  f"interleaved rounds ({probes[0]['rounds']} of them): the probe jobs of the OpenCL "
                  f"kernels at {probes[0]['points']} seeded random points, "
                  "the same jobs in the baselines (bench/baseline_omp.c: `openmp`, the plain loop over "
                  "the shared double reconstruction, and `openmp-float`, the like-for-like float loop "
                  "specialised per family, both gcc -O3 -march=native -fopenmp on all cores; "
                  "bench/baseline_scipy.py: map_coordinates on one thread, its value + gradient four "
                  "calls on central-difference volumes), the bound kernels and the peak microkernels. "
                  "× columns: how many times faster the kernel is (the median of per-round ratios, 95 % "
                  "interval). Peaks: "
                  f"{peaks_text(peaks)}. "
                  "Physical bound: the largest of the point's taps at the cached vector-load rate (a "
                  "float costs at least its share of a vector load from the L1 cache), its rows of taps at the volume-sized gather rate (a row, "
                  "contiguous along x, touches at least one fresh cache line), its coordinates in and "
                  "results out at the streaming rate, and its operations (counted from the filter's "
                  "formulas, src/jobs/probe.h) at the FMA rate.", "",
                  f"| filter | job | OpenCL ns | × openmp ({on(device)}) | × openmp-float ({on(device)}) | "
                  f"× scipy ({on(device)}) | loads / arith kernel ns | physical bound ns | fraction of "
                  "physical bound |",
                  "|---|---|---|---|---|---|---|---|---|"]
        lines += [f"| `{p['label']}` | {p['job']} | {float(p['ns_per_eval']):.1f} | "
                  f"{speedup(p, 'openmp')} | {speedup(p, 'openmp_float')} | {speedup(p, 'scipy')} | "
                  f"{perf_cell(p, 'loads_bound_ns_per_eval', '.1f')} / {perf_cell(p, 'arith_bound_ns_per_eval', '.1f')} | "
                  f"{perf_cell(p, 'physical_bound_ns_per_eval', '.1f', ' (' + str(p.get('physical_binding', '')) + ')')} | "
                  f"{perf_cell(p, 'fraction_of_physical_bound', '.2f')} |" for p in probes]
    lines += ["", "## Plots", ""]
    for name in sorted(os.listdir(os.path.join(results, "plots"))):
        if name.endswith(".png"):
            lines.append(f"![{name}](plots/{name})")
    if slope is not None:
        lines += ["", f"Probe cost of w3sinc against its taps (radius 1 to 7, brute force): log-log "
                  f"slope {slope['loglog']:.2f}; as a straight line, {slope['fixed_ns']:.0f} ns a point "
                  f"plus {slope['ns_per_tap']:.2f} ns a tap."]
    lines += ["", "## Images", ""]
    images = os.path.join(results, "images")
    for name in sorted(os.listdir(images)) if os.path.isdir(images) else []:
        if name.endswith(".png"):
            lines.append(f"![{name}](images/{name})")
    return "\n".join(lines) + "\n"


GENERATED = re.compile(r"(<!-- generated:(\w+) -->\n).*?(\n<!-- /generated:\2 -->)", re.S)


def fill_blocks(path, blocks):
    """Rewrites the file's generated blocks ({name: text}); a block of no known name is an error."""
    with open(path, encoding="utf-8") as f:
        text = f.read()

    def fill(m):
        if m.group(2) not in blocks:
            raise SystemExit(f"report.py: {path}: no generator for the block '{m.group(2)}'")
        return m.group(1) + blocks[m.group(2)] + m.group(3)
    atomic_write(path, lambda f: f.write(GENERATED.sub(fill, text)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", help="the results folder (make bench: results/)")
    parser.add_argument("--reconbench", default=os.path.join(HERE, "..", "build", "reconbench"),
                        help="the program whose `columns` gives the schema")
    parser.add_argument("--readme", help="a Markdown file whose generated blocks to rewrite")
    args = parser.parse_args()
    results = args.results
    columns_md = load_schema(args.reconbench)
    metrics = read(os.path.join(results, "metrics.csv"))
    quality = read(os.path.join(results, "quality.csv"))
    timings = read(os.path.join(results, "timings.csv"))
    table1 = read(os.path.join(results, "table1.csv"))
    run = read(os.path.join(results, "run.csv"))
    profiles = read(os.path.join(results, "profiles.csv"))
    perf_timings = read(os.path.join(results, "perf-timings.csv"))
    lattice = read(os.path.join(results, "lattice.csv"))
    precision = read(os.path.join(results, "precision.csv"))
    learn_labels(quality, metrics, timings, lattice, precision, profiles, perf_timings)
    rows = summary_rows(metrics, quality, timings, lattice)
    write_rows(os.path.join(results, "summary.csv"), rows)
    atomic_write(os.path.join(results, "COLUMNS.md"), lambda f: f.write(columns_md))
    plots = os.path.join(results, "plots")
    os.makedirs(plots, exist_ok=True)
    plot_fig4(profiles, os.path.join(plots, "fig4-passband.png"))
    plot_fig6(metrics, os.path.join(plots, "fig6-smoothing-postaliasing.png"))
    plot_fig7(metrics, os.path.join(plots, "fig7-overshoot.png"))
    plot_ripple(metrics, os.path.join(plots, "ripple-postaliasing.png"))
    plot_modern(metrics, os.path.join(plots, "modern-smoothing-postaliasing.png"))
    plot_cost_error(rows, os.path.join(plots, "cost-vs-error.png"))
    slope = plot_ns_taps(rows, timings, os.path.join(plots, "ns-vs-taps.png"))
    plot_resample(resample_sweep(timings), resample_fits(resample_sweep(timings)),
                  os.path.join(plots, "resample-vs-radius.png"))
    if lattice:
        pts, front = lattice_front(lattice_compared(lattice)[2], timings)
        plot_lattice_front(pts, front, os.path.join(plots, "lattice-front.png"))
        plot_lattice(lattice, timings, os.path.join(plots, "lattice-error.png"),
                     os.path.join(plots, "lattice-cost.png"))
    if precision:
        plot_precision(precision, os.path.join(plots, "precision-pareto.png"))
    front = pareto(rows)
    perf = perf_rows(perf_timings)
    if perf:
        write_rows(os.path.join(results, "perf.csv"), perf)
    resampling = resample_rows(timings)
    if resampling:
        write_rows(os.path.join(results, "resample.csv"), resampling)
    plot_pareto(rows, os.path.join(plots, "pareto.png"))
    text = readme(results, run, table1, rows, front, slope, perf, lattice, timings,
                  peak_ns(perf_timings), quality, precision, metrics)
    atomic_write(os.path.join(results, "README.md"), lambda f: f.write(text))
    if args.readme:
        fill_blocks(args.readme, {"provenance": provenance(run)})
    print(f"report: {len(rows)} filters in summary.csv, plots and README.md in {results}")


if __name__ == "__main__":
    main()
