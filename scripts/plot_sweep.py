#!/usr/bin/env python3
"""Plot an `ofc sweep` CSV (one row per run: index, the varied paths, the metrics of docs/reference/outputs.md, status,
rho_max, binding).

    /usr/bin/python3 scripts/plot_sweep.py SWEEP.csv --heatmap X Y --metric M --out FILE.png
    /usr/bin/python3 scripts/plot_sweep.py SWEEP.csv --vs X --metric M --out FILE.png

--heatmap: one cell per (X, Y) value pair, coloured by the mean of M over the runs of that pair
(its seeds), its value written in the cell; a logarithmic colour scale when every mean is positive
(--linear to turn it off). The cells where Theorem 1 holds for some rho (rho_max not empty: the
gains satisfy (B11)-(B14)) are outlined; cells with failed runs are marked.

--vs: M against X: every run as a point (one colour per seed), the median over the seeds as a
line and the min-max band; failed runs at the top as red crosses. Axes are logarithmic when the
values span more than a decade (--logx / --linx, --logy / --liny to choose).

The first line of the file (`# ofc ... sweep ...`) and any other line starting with '#' is skipped.
Other varied paths than X (and Y) are pooled with the seeds, with a warning when they vary.

Importable (scripts/report.py): read_sweep, varied_paths and figure(rows, csv, heatmap=(X, Y) or
vs=X, metric=M) return data and a matplotlib Figure; errors raise PlotError.
"""
import argparse
import collections
import types
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# What each metric is, with its unit (docs/reference/outputs.md). eps~_d: vector part of the attitude error quaternion.
METRICS = {
    "rms_att": r"RMS attitude error  RMS $\|\tilde\epsilon_d\|$",
    "max_att": r"max attitude error  max $\|\tilde\epsilon_d\|$",
    "final_att": r"final attitude error  $\|\tilde\epsilon_d(t_f)\|$",
    "rms_pos": r"RMS position error  RMS $\|\tilde x_d\|$ [m]",
    "max_pos": r"max position error  max $\|\tilde x_d\|$ [m]",
    "final_pos": r"final position error  $\|\tilde x_d(t_f)\|$ [m]",
    "chatter": r"chatter  RMS $\|u_k - u_{k-1}\|$ per sample [N m]",
    "spectral_radius": "sampled spectral radius",
    "rho_max": r"$\rho_{max}$ of Theorem 1",
}
# Varied paths shown in other units than the file's: (label, factor).
PATHS = {
    "sampling.period": ("sampling period T [ms]", 1e3),
    "simulation.t_final": (r"$t_f$ [s]", 1.0),
    "controller.Kp": (r"$K_p$", 1.0),
    "controller.Kv": (r"$K_v$", 1.0),
    "controller.Lp": (r"$L_p$", 1.0),
    "controller.Lv": (r"$L_v$", 1.0),
    "controller.Lambda_d": (r"$\Lambda_d$", 1.0),
    "controller.Lambda_e": (r"$\Lambda_e$", 1.0),
}


class PlotError(Exception):
    """A file that is not what the plot needs (the CLI prints it and exits 2)."""


def fail(message):
    raise PlotError(message)


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_sweep(path):
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    if not rows:
        fail(f"{path}: no runs")
    return rows


def need(rows, path, column):
    if column not in rows[0]:
        fail(f"{path}: no column '{column}' (columns: {', '.join(rows[0].keys())})")


def path_label(p):
    return PATHS.get(p, (p, 1.0))[0]


def path_factor(p):
    return PATHS.get(p, (p, 1.0))[1]


def metric_label(m):
    return METRICS.get(m, m)


def fmt(v):
    """Three significant digits; integers up to 10^5 written out (1131, not 1.13e+03)."""
    if not math.isfinite(v):
        return ""
    if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-2):
        return f"{v:.2e}".replace("e-0", "e-").replace("e+0", "e")
    if abs(v) >= 100:
        return f"{v:.0f}"
    return f"{v:.3g}"


def tick(v):
    """An axis value as written in the sweep file (up to 6 significant digits)."""
    return f"{v:.6g}"


def warn_pooled(rows, keep, path):
    skip = {"index", "sensor.seed", "status", "rho_max", "binding", "spectral_radius", *METRICS, *keep}
    varied = [c for c in rows[0] if c not in skip and len({r[c] for r in rows}) > 1]
    if varied:
        print(f"plot_sweep.py: warning: {path}: {', '.join(varied)} also vary and are pooled", file=sys.stderr)


def is_ok(r):
    return r.get("status", "ok") == "ok"


def heatmap(rows, args):
    x, y, m = args.heatmap[0], args.heatmap[1], args.metric
    for c in (x, y, m):
        need(rows, args.csv, c)
    warn_pooled(rows, {x, y}, args.csv)
    xs = sorted({number(r[x]) for r in rows})
    ys = sorted({number(r[y]) for r in rows})
    cells = collections.defaultdict(list)
    failed = collections.Counter()
    holds = {}
    for r in rows:
        key = (number(r[x]), number(r[y]))
        v = number(r[m])
        if is_ok(r) and math.isfinite(v):
            cells[key].append(v)
        if not is_ok(r):
            failed[key] += 1
        if "rho_max" in r:
            holds[key] = holds.get(key, False) or r["rho_max"] != ""
    mean = np.full((len(ys), len(xs)), np.nan)
    for (kx, ky), vs in cells.items():
        mean[ys.index(ky), xs.index(kx)] = np.mean(vs)
    finite = mean[np.isfinite(mean)]
    if finite.size == 0:
        fail(f"{args.csv}: no finite value of {m}")
    log = not args.linear and finite.min() > 0 and finite.max() / finite.min() > 3
    norm = mcolors.LogNorm(finite.min(), finite.max()) if log else mcolors.Normalize(finite.min(), finite.max())

    fig, ax = plt.subplots(figsize=(1.0 * len(xs) + 3.2, 0.75 * len(ys) + 2.4))
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("#d0d0d0")
    im = ax.imshow(np.ma.masked_invalid(mean), origin="lower", cmap=cmap, norm=norm, aspect="auto")
    bar = fig.colorbar(im, ax=ax, pad=0.02)
    bar.set_label(metric_label(m) + ("  (log scale)" if log else ""))
    for i in range(len(ys)):
        for j in range(len(xs)):
            v = mean[i, j]
            if math.isfinite(v):
                rgb = im.cmap(im.norm(v))[:3]
                light = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2] > 0.5
                ax.text(j, i, fmt(v), ha="center", va="center", fontsize=8, color="black" if light else "white")
            nf = failed[(xs[j], ys[i])]
            if nf:
                ax.text(j, i - 0.32, f"{nf} failed", ha="center", va="center", fontsize=6, color="red")
    # Theorem 1 region: the edges between cells where it holds and cells where it does not.
    if holds:
        inside = np.array([[holds.get((xs[j], ys[i]), False) for j in range(len(xs))] for i in range(len(ys))])
        for i in range(len(ys)):
            for j in range(len(xs)):
                if not inside[i, j]:
                    continue
                for di, dj, seg in ((0, -1, ([j - .5, j - .5], [i - .5, i + .5])), (0, 1, ([j + .5, j + .5], [i - .5, i + .5])),
                                    (-1, 0, ([j - .5, j + .5], [i - .5, i - .5])), (1, 0, ([j - .5, j + .5], [i + .5, i + .5]))):
                    ni, nj = i + di, j + dj
                    if not (0 <= ni < len(ys) and 0 <= nj < len(xs)) or not inside[ni, nj]:
                        ax.plot(*seg, color="#ff3030", lw=2.5, solid_capstyle="round")
    ax.set_xticks(range(len(xs)), [tick(v * path_factor(x)) for v in xs])
    ax.set_yticks(range(len(ys)), [tick(v * path_factor(y)) for v in ys])
    ax.set_xlabel(path_label(x) + f"   ({x})")
    ax.set_ylabel(path_label(y) + f"   ({y})")
    per = max(len(v) for v in cells.values())
    title = args.title or f"{os.path.basename(args.csv)}: mean of {m} over the {per} run(s) of each cell"
    if holds and any(holds.values()):
        title += "\n" + r"red outline: Theorem 1 holds for some $\rho$ ((B11)-(B14), $\rho_{max}$ exists)"
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def spread(values):
    span = max(values) / min(values) if min(values) > 0 else 0
    return span


def vs(rows, args):
    x, m = args.vs, args.metric
    for c in (x, m):
        need(rows, args.csv, c)
    warn_pooled(rows, {x}, args.csv)
    f = path_factor(x)
    seeds = sorted({r.get("sensor.seed", "") for r in rows}, key=number)
    xs = sorted({number(r[x]) for r in rows})
    groups = collections.defaultdict(list)
    fails = []
    fig, ax = plt.subplots(figsize=(8, 4.8))
    cmap = plt.get_cmap("tab10")
    for si, s in enumerate(seeds):
        px, py = [], []
        for r in rows:
            if r.get("sensor.seed", "") != s:
                continue
            v = number(r[m])
            if not is_ok(r):
                fails.append(number(r[x]) * f)
            elif math.isfinite(v):
                px.append(number(r[x]) * f)
                py.append(v)
                groups[number(r[x])].append(v)
        label = f"seed {s}" if s else "runs"
        ax.scatter(px, py, s=14, color=cmap(si % 10), alpha=0.75, label=label, zorder=3, linewidths=0)
    gx = [v for v in xs if groups[v]]
    if not gx:
        fail(f"{args.csv}: no finite value of {m}")
    lo = [min(groups[v]) for v in gx]
    hi = [max(groups[v]) for v in gx]
    med = [float(np.median(groups[v])) for v in gx]
    px = [v * f for v in gx]
    ax.fill_between(px, lo, hi, color="0.6", alpha=0.3, label="min-max over seeds", zorder=1)
    ax.plot(px, med, color="black", lw=1.6, marker="o", ms=3, label="median", zorder=4)
    allv = [v for g in groups.values() for v in g]
    logy = args.logy or (not args.liny and min(allv) > 0 and spread(allv) > 10)
    logx = args.logx or (not args.linx and min(xs) > 0 and spread(xs) > 10)
    if logy:
        ax.set_yscale("log")
    if logx:
        ax.set_xscale("log")
    if len(px) <= 40:
        # The swept values as ticks, thinned where they crowd (at least 4% of the axis apart).
        t = np.log10(px) if logx else np.asarray(px, dtype=float)
        span = (t.max() - t.min()) or 1.0
        kept = [0]
        for i in range(1, len(px)):
            if t[i] - t[kept[-1]] >= 0.04 * span:
                kept.append(i)
        if kept[-1] != len(px) - 1:  # the last value always shows
            kept[-1] = len(px) - 1
        ax.set_xticks([px[i] for i in kept], [tick(px[i]) for i in kept])
        ax.minorticks_off()
        ax.set_xticks(px, minor=True)
        ax.tick_params(axis="x", which="minor", length=3)
    if fails:
        top = ax.get_ylim()[1]
        ax.scatter(fails, [top] * len(fails), marker="x", color="red", s=30, clip_on=False, zorder=5,
                   label=f"failed run ({len(fails)})")
    note = ""
    if "rho_max" in rows[0]:
        holds = sorted({number(r[x]) * f for r in rows if r["rho_max"] != ""})
        if len(holds) == len(xs):
            note = "\n" + r"Theorem 1 ((B11)-(B14)) holds for some $\rho$ at every value"
        elif not holds:
            note = "\n" + r"Theorem 1 ((B11)-(B14)) holds at no value"
        else:
            ax.scatter(holds, [ax.get_ylim()[0]] * len(holds), marker="^", color="#ff3030", s=25, clip_on=False,
                       zorder=5, label=r"Theorem 1 holds ($\rho_{max}$ exists)")
    ax.set_xlabel(path_label(x) + ("" if path_label(x) == x else f"   ({x})"))
    ax.set_ylabel(metric_label(m))
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7, ncol=2 if len(seeds) > 4 else 1, loc="best")
    per = max(len(g) for g in groups.values())
    ax.set_title((args.title or f"{os.path.basename(args.csv)}: {m} against {x}, {per} run(s) per value") + note, fontsize=9)
    fig.tight_layout()
    return fig


def varied_paths(rows):
    """The varied scenario paths: the columns between `index` and the first metric."""
    cols = list(rows[0].keys())
    out = []
    for c in cols[1:]:
        if c in METRICS or c in ("status", "rho_max", "binding"):
            break
        out.append(c)
    return out


def figure(rows, csv, heatmap=None, vs=None, metric="chatter", title=None, **flags):
    """The --heatmap X Y or --vs X plot of `rows` (read_sweep(csv)) as a Figure."""
    opts = dict(linear=False, logx=False, linx=False, logy=False, liny=False)
    opts.update(flags)
    args = types.SimpleNamespace(csv=csv, heatmap=heatmap, vs=vs, metric=metric, title=title, **opts)
    return globals()["heatmap"](rows, args) if heatmap else globals()["vs"](rows, args)


def main():
    try:
        cli()
    except PlotError as e:
        print(f"plot_sweep.py: error: {e}", file=sys.stderr)
        sys.exit(2)


def cli():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("csv", help="ofc sweep CSV")
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--heatmap", nargs=2, metavar=("X", "Y"), help="heat map over two varied paths")
    mode.add_argument("--vs", metavar="X", help="metric against one varied path, with the seed spread")
    p.add_argument("--metric", required=True, help="a metric column (rms_att, chatter, final_att, ...)")
    p.add_argument("--out", required=True, help="PNG file")
    p.add_argument("--title")
    p.add_argument("--linear", action="store_true", help="heat map: linear colour scale")
    p.add_argument("--logx", action="store_true")
    p.add_argument("--linx", action="store_true")
    p.add_argument("--logy", action="store_true")
    p.add_argument("--liny", action="store_true")
    args = p.parse_args()
    rows = read_sweep(args.csv)
    fig = heatmap(rows, args) if args.heatmap else vs(rows, args)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=130)
    print(args.out)


if __name__ == "__main__":
    main()
