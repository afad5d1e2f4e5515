#!/usr/bin/env python3
"""Convergence of an `ofc tune` run: J of every evaluation and the best feasible J so far,
against the evaluation index, from the evaluations CSV (results/<name>.evaluations.csv).

    /usr/bin/python3 scripts/plot_tune.py results/tune_spacecraft.evaluations.csv [-o FILE.png]

Importable (scripts/report.py): read_evaluations, convergence_figure and front_figure (RMS
attitude error against chatter of every evaluation, the non-dominated ones joined) return data
and matplotlib Figures. Lines starting with '#' (the `# ofc VERSION tune FILE` line) are skipped.
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_evaluations(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def convergence_figure(rows):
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
    if not all(feasible):
        ax.semilogy([x for x, f in zip(k, feasible) if not f], [j for j, f in zip(J, feasible) if not f], "x", color="tab:red", label="infeasible")
    ax.semilogy(k, best, "-", color="tab:blue", label="best feasible so far")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("J (objective, log scale)")
    ax.set_title("tuning convergence", fontsize=10, loc="left")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def front_figure(rows, error="rms_att", effort="chatter"):
    """Every evaluation as (effort, error); the feasible non-dominated ones (no other feasible
    evaluation has both less chatter and less error) joined as the front; the best J ringed."""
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
        ax.plot([p[0] for p in front], [p[1] for p in front], "-o", ms=4, color="tab:blue", label="non-dominated (front)", zorder=3)
        best = min(feas, key=lambda p: p[3])
        ax.scatter([best[0]], [best[1]], s=90, facecolors="none", edgecolors="black", lw=1.5, label="best feasible J", zorder=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(effort + (r"  RMS $\|u_k - u_{k-1}\|$ per sample (command units)" if effort == "chatter" else ""))
    ax.set_ylabel(error + (r"  RMS $\|\tilde\epsilon_d\|$ [-]" if error == "rms_att" else ""))
    ax.set_title("tuning: tracking error against chatter", fontsize=10, loc="left")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--out", help="PNG file (default: <csv stem>.png)")
    a = ap.parse_args()
    fig = convergence_figure(read_evaluations(a.csv))
    out = a.out or (a.csv[:-4] if a.csv.endswith(".csv") else a.csv) + ".png"
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
