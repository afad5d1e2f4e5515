#!/usr/bin/env python3
"""Figures of an `ofc tune` run: convergence (J of every evaluation and the best feasible J so
far against the evaluation index, one curve per tuning of a front) from the evaluations CSV, and
the error-vs-chatter front from `--pareto`'s front CSV, with the base (paper) gains marked.

    python3 scripts/plot_tune.py results/tune_spacecraft.evaluations.csv [--front results/tune_spacecraft.front.csv] [-o DIR]

Importable: make_figures(evaluations_csv, front_csv=None) -> [(caption, matplotlib Figure)].
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def convergence_figure(evaluations_csv):
    rows = _rows(evaluations_csv)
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


def front_figure(front_csv):
    rows = _rows(front_csv)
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
    figs = [("Tuning convergence: J of every evaluation and the best feasible J so far", convergence_figure(evaluations_csv))]
    if front_csv and os.path.exists(front_csv):
        figs.append(("Error-vs-chatter front on the held-out seeds, base gains marked", front_figure(front_csv)))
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
