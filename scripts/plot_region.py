#!/usr/bin/env python3
"""Figures of an `ofc region` result: the radius along every direction of zeta(0) beside
Theorem 1's Omega_rho radius, and the 2-D slice (converging set and the theorem's region in the
same axes).

    /usr/bin/python3 scripts/plot_region.py results/<name>_region.json [--out DIR]
    /usr/bin/python3 scripts/plot_region.py results/ [--out DIR]      # every *_region.json there

Importable: make_figures(json_path) -> [(caption, matplotlib Figure), ...].
"""
import argparse
import csv
import glob
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Ellipse


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def make_figures(json_path):
    """[(caption, Figure)] for one `ofc region` JSON; the CSVs are read from beside it."""
    with open(json_path) as f:
        j = json.load(f)
    folder = os.path.dirname(os.path.abspath(json_path))
    theorem = j.get("theorem_radius")
    figs = []

    rows = _rows(os.path.join(folder, j["csv"]))
    k = [int(r["direction"]) for r in rows]
    radius = [float(r["radius"]) for r in rows]
    capped = [r["capped"] == "1" for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 4))
    ax.semilogy([x for x, c in zip(k, capped) if not c], [r for r, c in zip(radius, capped) if not c], "o",
                color="tab:blue", label="radius (bisection: largest converging ||zeta(0)||)")
    if any(capped):
        ax.semilogy([x for x, c in zip(k, capped) if c], [r for r, c in zip(radius, capped) if c], "^",
                    color="tab:green", label="capped (converges at the ceiling: max_scale or |eps~| = 1)")
    ax.axhline(j["median"], color="tab:blue", ls=":", lw=1, label="median %.3g" % j["median"])
    if theorem:
        ax.axhline(theorem, color="tab:red", lw=1.5, label="Theorem 1: Omega_rho radius %.3g (rho = %.3g)" % (theorem, j["rho"]))
    else:
        ax.plot([], [], " ", label="Theorem 1: no Omega_rho ((B11)-(B14) hold at no rho)")
    ax.set_xlabel("direction of zeta(0) (seed %s)" % j["seed"])
    ax.set_ylabel("||zeta(0)||")
    ax.set_title("%s: radius of convergence along %d directions" % (j["name"], j["directions"]), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    ratio = " Median / theorem radius = %.3g." % (j["median"] / theorem) if theorem else " (B11)-(B14) hold at no rho: no theorem radius."
    figs.append(("Radius of convergence of %s along %d seeded directions of zeta(0) (tolerance %g at t_final = %g s, "
                 "resolution %g), beside Theorem 1's Omega_rho.%s" % (j["name"], j["directions"], j["tolerance"], j["t_final"],
                                                                      j["resolution"], ratio), fig))

    s = j.get("slice")
    if s:
        srows = _rows(os.path.join(folder, s["csv"]))
        x = [float(r["x"]) for r in srows]
        y = [float(r["y"]) for r in srows]
        fig, ax = plt.subplots(figsize=(6, 5.5))
        ax.fill(x + x[:1], y + y[:1], color="tab:blue", alpha=0.25, label="converging set (bisection boundary)")
        ax.plot(x + x[:1], y + y[:1], ".-", color="tab:blue", lw=1)
        xl = max(max(abs(v) for v in x), 1e-12)
        yl = max(max(abs(v) for v in y), 1e-12)
        if theorem:
            ax.add_patch(Ellipse((0, 0), 2 * theorem, 2 * theorem, fill=False, color="tab:red", lw=1.5,
                                 label="Theorem 1: Omega_rho (radius %.3g)" % theorem))
            xl, yl = max(xl, theorem), max(yl, theorem)
        else:
            ax.plot([], [], " ", label="Theorem 1: no Omega_rho ((B11)-(B14) hold at no rho)")
        ax.set_xlim(-1.1 * xl, 1.1 * xl)
        ax.set_ylim(-1.1 * yl, 1.1 * yl)
        lim = min(xl, yl)
        ax.axhline(0, color="0.7", lw=0.5)
        ax.axvline(0, color="0.7", lw=0.5)
        ax.set_xlabel(s["labels"][0])
        ax.set_ylabel(s["labels"][1])
        ax.set_title("%s: slice of zeta(0) in (%s, %s)" % (j["name"], s["labels"][0], s["labels"][1]), fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
        if theorem and theorem < 0.05 * lim:
            # The theorem's region is too small to see at this scale: an inset around it.
            ins = ax.inset_axes([0.04, 0.04, 0.3, 0.3])
            ins.fill(x + x[:1], y + y[:1], color="tab:blue", alpha=0.25)
            ins.add_patch(Ellipse((0, 0), 2 * theorem, 2 * theorem, fill=False, color="tab:red", lw=1.5))
            ins.set_xlim(-3 * theorem, 3 * theorem)
            ins.set_ylim(-3 * theorem, 3 * theorem)
            ins.tick_params(labelsize=6)
            ins.set_title("zoom x%.0f" % (lim / (3 * theorem)), fontsize=7)
        fig.tight_layout()
        figs.append(("2-D slice of zeta(0) in (%s, %s) of %s: the converging set found along %d directions in that plane "
                     "and Theorem 1's region in the same axes." % (s["labels"][0], s["labels"][1], j["name"], len(srows)), fig))
    return figs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="an ofc region JSON, or a folder holding *_region.json")
    ap.add_argument("--out", help="folder for the PNGs (default: beside the JSON)")
    a = ap.parse_args()
    paths = sorted(glob.glob(os.path.join(a.results, "*_region.json"))) if os.path.isdir(a.results) else [a.results]
    for p in paths:
        out = a.out or os.path.dirname(os.path.abspath(p))
        os.makedirs(out, exist_ok=True)
        stem = os.path.basename(p)[: -len(".json")]
        for i, (caption, fig) in enumerate(make_figures(p)):
            name = os.path.join(out, "%s_%s.png" % (stem, ["radii", "slice"][i]))
            fig.savefig(name, dpi=120)
            plt.close(fig)
            print(name)


if __name__ == "__main__":
    main()
