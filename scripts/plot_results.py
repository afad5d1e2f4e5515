#!/usr/bin/env python3
"""Plot ofc simulate CSVs (columns of docs/reference/outputs.md) as in the paper's Figs. 1-2.

    /usr/bin/python3 scripts/plot_results.py results/A.csv [results/B.csv ...] --out results/plots/

For each CSV, <out>/<name>.png with stacked panels: tracking errors (position x~_d and attitude
eps~_d apart), estimation errors e_e (output feedback), commands u (force and moment apart) and
tau (manipulator), and V (B1) on a log scale. With two or more CSVs, also
<out>/compare__<name1>__<name2>....png: the error norms and command norms of each run overlaid.

The CSV does not say how many of the m = n + 3l error columns are positions. For every system
of ofc either n = 0 or n = m / 2 (k translating bodies: n = 3k, l = k; the arm: n = 3, l = 1), so
it is found from, in order: --positions; tau_* columns (the arm); rms_pos in <name>.metrics.json
beside the CSV; configs/<name>.json of this repository; otherwise n = 0 (attitude only).

Importable (scripts/report.py): read_csv, position_count, run_figure and comparison_figure
return data and matplotlib Figures; errors raise PlotError.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class PlotError(Exception):
    """A file that is not what the plot needs (the CLI prints it and exits 2)."""


def fail(message):
    raise PlotError(message)


def read_csv(path):
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or not rows[0] or rows[0][0] != "t":
        fail(f"{path}: not an ofc simulate CSV (expected a header starting with 't' and at least one row)")
    try:
        data = np.array([[float(x) for x in row] for row in rows[1:] if row], dtype=float)
    except ValueError as e:
        fail(f"{path}: {e}")
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def group(cols, prefix):
    """Columns prefix1..prefixK in order."""
    k = 1
    out = []
    while f"{prefix}{k}" in cols:
        out.append(cols[f"{prefix}{k}"])
        k += 1
    return out


def position_count(path, cols, forced):
    m = len(group(cols, "ed_"))
    if forced is not None:
        if not 0 <= forced <= m:
            fail(f"{path}: --positions {forced}: expected 0 .. {m} (the number of ed_* columns)")
        return forced
    if "tau_1" in cols:
        return m // 2
    stem = os.path.splitext(path)[0]
    metrics = stem + ".metrics.json"
    if os.path.isfile(metrics):
        with open(metrics) as f:
            return m // 2 if "rms_pos" in json.load(f) else 0
    scenario = os.path.join(REPO, "configs", os.path.basename(stem) + ".json")
    if os.path.isfile(scenario):
        with open(scenario) as f:
            system = json.load(f).get("system", {})
        return m // 2 if system.get("translation") or system.get("type") == "manipulator" else 0
    return 0


def labels(symbol, sub, count, per_body=3):
    """Mathtext labels symbol_{sub,j}; with several bodies symbol_{sub i,j}, as the paper's Q~_di."""
    if count <= per_body:
        return [rf"${symbol}_{{{sub}{',' if sub else ''}{j + 1}}}$" for j in range(count)]
    return [rf"${symbol}_{{{sub}{j // per_body + 1},{j % per_body + 1}}}$" for j in range(count)]


def panel(ax, t, series, names, ylabel, title, log=False):
    for y, name in zip(series, names):
        (ax.semilogy if log else ax.plot)(t, positive(np.abs(y)) if log else y, lw=0.9, label=name)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10, loc="left")
    ax.grid(True, alpha=0.3)
    if len(names) > 1:  # beside the panel, never over the curves
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def run_panels(cols, n):
    """(series, labels, ylabel, title, log) for one run."""
    ed, ee, u, tau = (group(cols, p) for p in ("ed_", "ee_", "u_", "tau_"))
    arm = bool(tau)
    out = []
    for name, e, sub in (("tracking error", ed, "d"), ("estimation error", ee, "e")):
        if e and n:
            out.append((e[:n], labels(r"\tilde{x}", sub, n), "[m]", f"position {name}", False))
        if len(e) > n:
            out.append((e[n:], labels(r"\tilde{\epsilon}", sub, len(e) - n), "[-]",
                        f"attitude {name} (quaternion vector part, dimensionless)", False))
    where = " at the end effector" if arm else ""
    if n:
        out.append((u[:n], labels("f", "", n), "[N]", "command u: force" + where, False))
    if len(u) > n:
        out.append((u[n:], labels("m", "", len(u) - n), "[N m]", "command u: moment" + where, False))
    if arm:
        out.append((tau, labels(r"\tau", "", len(tau), 6), "[N m]", r"joint torques $\tau = J^T u$", False))
    if "V" in cols:
        out.append(([cols["V"]], ["V"], "[J]", "Lyapunov function V (B1), true state and observer", True))
    return out


def run_figure(name, cols, n):
    """The stacked panels of one run (the paper's Figs. 1-2 layout) as a Figure."""
    panels = run_panels(cols, n)
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9, 1.9 * len(panels) + 0.8), squeeze=False)
    for ax, p in zip(axes[:, 0], panels):
        panel(ax, cols["t"], *p)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(name)
    fig.tight_layout()
    return fig


def plot_run(path, cols, n, out_dir):
    name = os.path.splitext(os.path.basename(path))[0]
    fig = run_figure(name, cols, n)
    target = os.path.join(out_dir, name + ".png")
    fig.savefig(target, dpi=120)
    plt.close(fig)
    return target


def norm(series):
    return np.sqrt(sum(y**2 for y in series))


def positive(y):
    """Values <= 0 (an exact zero, e.g. a norm at t = 0) as NaN: a gap on a log axis, not a warning."""
    y = np.asarray(y, dtype=float)
    return np.where(y > 0, y, np.nan)


def comparison_figure(runs):
    """runs: (name, cols, n). Error and command norms overlaid, one panel per unit. The legend
    gives each run's chatter: the RMS increment of the actuator command (u, or tau for the arm)
    between logged rows, which is the `chatter` metric when every sample is logged."""
    rows = {}  # key -> (ylabel, title), in display order
    for name, cols, n in runs:
        if n:
            rows["pos"] = (r"$\|\tilde{x}_d\|$ [m]", "position tracking error norm")
        rows["att"] = (r"$\|\tilde{\epsilon}_d\|$ [-]", "attitude tracking error norm (dimensionless)")
    for name, cols, n in runs:
        if "tau_1" in cols:
            rows["tau"] = (r"$\|\tau\|$ [N m]", "joint torque norm")
        else:
            if n:
                rows["force"] = (r"$\|f\|$ [N]", "command norm: force")
            rows["moment"] = (r"$\|m\|$ [N m]", "command norm: moment")
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(9, 2.4 * len(rows) + 0.8), squeeze=False)
    ax = dict(zip(rows, axes[:, 0]))
    for i_run, (name, cols, n) in enumerate(runs):
        z = 2 + len(runs) - i_run  # the first run (output feedback, the quieter one) on top, not hidden
        t, ed, u, tau = cols["t"], group(cols, "ed_"), group(cols, "u_"), group(cols, "tau_")
        c = np.array(tau or u)
        chatter = np.sqrt(np.mean(np.sum(np.diff(c, axis=1) ** 2, axis=0))) if c.shape[1] > 1 else 0.0
        if n:
            ax["pos"].semilogy(t, positive(norm(ed[:n])), lw=0.9, label=name, zorder=z)
        ax["att"].semilogy(t, positive(norm(ed[n:])), lw=0.9, label=name, zorder=z)
        curves = [("tau", tau)] if tau else ([("force", u[:n])] if n else []) + [("moment", u[n:])]
        for i, (key, series) in enumerate(curves):
            ax[key].plot(t, norm(series), lw=0.8, alpha=0.8, zorder=z, label=f"{name}\nchatter {chatter:.3g}" if i == 0 else name)
    for key, a in ax.items():
        if key in ("pos", "att"):
            # An error that starts at (nearly) zero (the arm) would stretch the log axis over 10
            # decades and flatten the run: show 5 decades below the largest value.
            lo, hi = a.get_ylim()
            a.set_ylim(max(lo, hi * 1e-5), hi)
        a.set_ylabel(rows[key][0])
        a.set_title(rows[key][1], fontsize=10, loc="left")
        a.grid(True, alpha=0.3, which="major")
        a.grid(True, alpha=0.08, which="minor")
        a.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("comparison: " + " vs ".join(name for name, _, _ in runs))
    fig.tight_layout()
    return fig


def plot_comparison(runs, out_dir):
    fig = comparison_figure(runs)
    target = os.path.join(out_dir, "compare__" + "__".join(name for name, _, _ in runs) + ".png")
    fig.savefig(target, dpi=120)
    plt.close(fig)
    return target


def main():
    try:
        cli()
    except PlotError as e:
        print(f"plot_results.py: error: {e}", file=sys.stderr)
        sys.exit(2)


def cli():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv", nargs="+", help="CSV files written by `ofc simulate`")
    parser.add_argument("--out", default="results/plots", help="output folder (created if missing)")
    parser.add_argument("--positions", type=int, help="number n of position columns among ed_* (default: inferred)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    runs = []
    for path in args.csv:
        cols = read_csv(path)
        n = position_count(path, cols, args.positions)
        print(plot_run(path, cols, n, args.out))
        runs.append((os.path.splitext(os.path.basename(path))[0], cols, n))
    if len(runs) > 1:
        print(plot_comparison(runs, args.out))


if __name__ == "__main__":
    main()
