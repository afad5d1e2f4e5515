#!/usr/bin/env python3
"""Convergence of an `ofc tune` run: J of every evaluation and the best feasible J so far,
against the evaluation index, from the evaluations CSV (results/<name>.evaluations.csv).

    python3 scripts/plot_tune.py results/tune_spacecraft.evaluations.csv [-o FILE.png]
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--out", help="PNG file (default: <csv stem>.png)")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    k = [int(r["eval"]) for r in rows]
    J = [float(r["J"]) for r in rows]
    feasible = [r["feasible"] == "1" for r in rows]
    best, b = [], math.inf
    for j, f in zip(J, feasible):
        if f and j < b:
            b = j
        best.append(b if b < math.inf else float("nan"))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogy([x for x, f in zip(k, feasible) if f], [j for j, f in zip(J, feasible) if f], ".", color="0.6", label="feasible evaluation")
    ax.semilogy([x for x, f in zip(k, feasible) if not f], [j for j, f in zip(J, feasible) if not f], "x", color="tab:red", label="infeasible")
    ax.semilogy(k, best, "-", color="tab:blue", label="best feasible so far")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("J")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    out = a.out or (a.csv[:-4] if a.csv.endswith(".csv") else a.csv) + ".png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
