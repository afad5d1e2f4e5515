#!/usr/bin/env python3
"""Figures of an `ofc tune` run: convergence (J of every evaluation and the best feasible J so
far against the evaluation index, one curve per tuning of a front) from the evaluations CSV, and
the error-vs-chatter front from `--pareto`'s front CSV, with the base (paper) gains marked.

    python3 scripts/plot_tune.py results/tune_spacecraft.evaluations.csv [--front results/tune_spacecraft.front.csv] [-o DIR]

Importable (scripts/report.py): read_evaluations(path) -> rows; convergence_figure(rows),
evaluations_figure(rows) (error against chatter of every evaluation, the non-dominated ones
joined) and front_figure(front_rows) return matplotlib Figures; make_figures(evaluations_csv,
front_csv=None) -> [(caption, Figure)]. Lines starting with '#' (`# ofc VERSION tune ...`) are skipped.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_evaluations(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def convergence_figure(rows):
    points = sorted({r.get("point", "0") for r in rows}, key=int)
    fig, ax = plt.subplots(figsize=(7, 4))
    many = len(points) > 1
    for n, p in enumerate(points):
        sel = [r for r in rows if r.get("point", "0") == p]
        k = [int(r["eval"]) for r in sel]
        J = [float(r["J"]) for r in sel]
        feasible = [r["feasible"] == "1" for r in sel]
        best, b = [], math.inf
        for j, f in zip(J, feasible):
            if f and j < b:
                b = j
            best.append(b if b < math.inf else float("nan"))
        color = plt.cm.viridis(n / max(1, len(points) - 1)) if many else "tab:blue"
        if not many:
            ax.semilogy([x for x, f in zip(k, feasible) if f], [j for j, f in zip(J, feasible) if f], ".", color="0.6", label="feasible evaluation")
            bad = [(x, j) for x, f, j in zip(k, feasible, J) if not f]
            if bad:
                ax.semilogy(*zip(*bad), "x", color="tab:red", label="infeasible")
        ax.semilogy(k, best, "-", color=color, label=f"best feasible, point {p}" if many else "best feasible so far")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("J (objective of its own tuning)")
    ax.legend(fontsize="small", ncol=2 if len(points) > 4 else 1)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def evaluations_figure(rows, error="rms_att", effort="chatter"):
    """Every evaluation as (effort, error); the feasible non-dominated ones (no other feasible
    evaluation has both less chatter and less error) joined; the best J ringed."""
    pts = [(number(r[effort]), number(r[error]), r["feasible"] == "1", number(r["J"])) for r in rows]
    pts = [p for p in pts if math.isfinite(p[0]) and math.isfinite(p[1]) and p[0] > 0 and p[1] > 0]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    feas = [p for p in pts if p[2]]
    ax.scatter([p[0] for p in feas], [p[1] for p in feas], s=14, color="0.55", label="feasible evaluation", zorder=2)
    inf = [p for p in pts if not p[2]]
    if inf:
        ax.scatter([p[0] for p in inf], [p[1] for p in inf], s=18, marker="x", color="tab:red", label="infeasible", zorder=2)
    front, lowest = [], math.inf
    for p in sorted(feas):
        if p[1] < lowest:
            front.append(p)
            lowest = p[1]
    if front:
        ax.plot([p[0] for p in front], [p[1] for p in front], "-o", ms=4, color="tab:blue", label="non-dominated evaluations", zorder=3)
        best = min(feas, key=lambda p: p[3])
        ax.scatter([best[0]], [best[1]], s=90, facecolors="none", edgecolors="black", lw=1.5, label="best feasible J", zorder=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(effort + (r"  RMS $\|c_k - c_{k-1}\|$ per sample [N m]" if effort == "chatter" else ""))
    ax.set_ylabel(error + (r"  RMS $\|\tilde\epsilon_d\|$ [-]" if error == "rms_att" else " [m]" if error == "rms_pos" else ""))
    ax.set_title("tuning: tracking error against chatter, every evaluation (search seeds)", fontsize=10, loc="left")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def front_figure(rows):
    """The front CSV of `ofc tune --pareto` (rows as read_evaluations reads them)."""
    base = [r for r in rows if r["point"] == "base"]
    tuned = [r for r in rows if r["point"] != "base" and r["error_holdout"] and r["chatter_holdout"]]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    on = sorted((float(r["chatter_holdout"]), float(r["error_holdout"])) for r in tuned if r["non_dominated"] == "1")
    if on:
        ax.plot(*zip(*on), "-", color="tab:blue", alpha=0.5, label="front (non-dominated tuned points)")
    for r in tuned:
        c, E = float(r["chatter_holdout"]), float(r["error_holdout"])
        ax.plot(c, E, "o", color="tab:blue" if r["non_dominated"] == "1" else "0.6")
        ax.annotate(f"w={float(r['chatter_weight']):.2g}", (c, E), textcoords="offset points", xytext=(5, 4), fontsize="x-small")
    for r in base:
        ax.plot(float(r["chatter_holdout"]), float(r["error_holdout"]), "*", color="tab:red", markersize=14, label="base gains (the paper's)")
    ax.plot([], [], "o", color="tab:blue", label="tuned point (chatter weight w)")
    ax.set_xlabel("chatter on the held-out seeds [N m]: rms change of the command per sample")
    ax.set_ylabel("error E = objective without its chatter term, held-out")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def make_figures(evaluations_csv, front_csv=None):
    figs = [("Tuning convergence: J of every evaluation and the best feasible J so far", convergence_figure(read_evaluations(evaluations_csv)))]
    if front_csv and os.path.exists(front_csv):
        figs.append(("Error-vs-chatter front on the held-out seeds, base gains marked", front_figure(read_evaluations(front_csv))))
    return figs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="evaluations CSV")
    ap.add_argument("--front", help="front CSV of `ofc tune --pareto`")
    ap.add_argument("-o", "--out", help="folder for the PNGs (default: the CSV's folder)")
    a = ap.parse_args()
    stem = os.path.basename(a.csv[:-4] if a.csv.endswith(".csv") else a.csv)
    out = a.out or os.path.dirname(a.csv) or "."
    os.makedirs(out, exist_ok=True)
    for name, (_, fig) in zip(["convergence", "front"], make_figures(a.csv, a.front)):
        path = os.path.join(out, f"{stem}.{name}.png")
        fig.savefig(path, dpi=120)
        print(path)


if __name__ == "__main__":
    main()
