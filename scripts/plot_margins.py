#!/usr/bin/env python3
"""Figures of an `ofc margins` result: each stress's metrics (rms_att, rms_pos relative to the
nominal run's) against the stress, with the bound and the limit marked; the sampling period
beside the linearisation's spectral-radius limit.

    /usr/bin/python3 scripts/plot_margins.py results/<name>_margins.json [--out DIR]
    /usr/bin/python3 scripts/plot_margins.py results/ [--out DIR]      # every *_margins.json there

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

LABELS = {
    "model_scale": "controller model inertia/mass x factor",
    "noise_power": "sensor noise power",
    "bits": "quantisation bits",
    "period": "sampling period T [s]",
    "friction": "plant friction x factor",
}


def make_figures(json_path):
    """[(caption, Figure)] for one `ofc margins` JSON; the curves CSV is read from beside it."""
    with open(json_path) as f:
        j = json.load(f)
    folder = os.path.dirname(os.path.abspath(json_path))
    with open(os.path.join(folder, j["curves_csv"])) as f:
        points = list(csv.DictReader(f))
    nominal = j["nominal"]
    stresses = []
    for row in j["table"]:
        if row["stress"] not in stresses:
            stresses.append(row["stress"])
    n = len(stresses)
    cols = 2 if n > 1 else 1
    rows_ = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows_, cols, figsize=(5.2 * cols, 3.4 * rows_), squeeze=False)
    metrics = [("rms_att", "tab:blue")]
    if nominal.get("rms_pos") is not None:
        metrics.append(("rms_pos", "tab:orange"))
    for ax, name in zip(axes.flat, stresses):
        pts = [p for p in points if p["stress"] == name]
        for metric, color in metrics:
            xs, ys, ok = [], [], []
            for p in pts:
                if p[metric] == "":
                    continue
                xs.append(float(p["value"]))
                ys.append(float(p[metric]) / nominal[metric])
                ok.append(p["meets_bound"] == "1")
            order = sorted(range(len(xs)), key=lambda i: xs[i])
            ax.plot([xs[i] for i in order], [ys[i] for i in order], "-", color=color, lw=0.8, alpha=0.6)
            ax.plot([x for x, o in zip(xs, ok) if o], [y for y, o in zip(ys, ok) if o], "o", ms=4, color=color,
                    label="%s / nominal" % metric)
            ax.plot([x for x, o in zip(xs, ok) if not o], [y for y, o in zip(ys, ok) if not o], "x", ms=6, color=color)
        failed = [float(p["value"]) for p in pts if p["status"] != "ok"]
        for x in failed:
            ax.axvline(x, color="0.5", lw=0.6, ls=":")
        ax.axhline(j["rms_factor"], color="k", lw=1, ls="--", label="bound %gx nominal" % j["rms_factor"])
        for row in j["table"]:
            if row["stress"] == name and row["limit"] is not None:
                ax.axvline(row["limit"], color="tab:red", lw=1.5,
                           label="limit %.3g (%s)" % (row["limit"], row["direction"]) if row["bound_hit"] else
                           "no limit up to %.3g" % row["limit"])
            if row["stress"] == name:
                ax.axvline(row["nominal"], color="tab:green", lw=1, ls="-.")
        if name == "period" and j.get("spectral_radius_period_limit"):
            T = j["spectral_radius_period_limit"]["period"]
            ax.axvline(T, color="tab:purple", lw=1.5, ls="--", label="spectral radius 1 at %.4g s" % T)
        ax.set_xscale("linear" if name == "bits" else "log")
        ax.set_yscale("log")
        ax.set_xlabel(LABELS.get(name, name) + (" (nominal: green)"), fontsize=8)
        ax.set_ylabel("metric / nominal", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6.5, loc="best")
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("%s: margins (x: failed bound, dotted: run not ok)" % j["name"], fontsize=10)
    fig.tight_layout()
    caption = ("Margins of %s: each stress alone from the nominal scenario, rms metrics relative to the nominal run, "
               "the bound (%gx) and the limit found by bisection" % (j["name"], j["rms_factor"]))
    if j.get("spectral_radius_period_limit"):
        caption += "; the sampling period beside the linearisation's spectral-radius limit (%.4g s)" % \
                   j["spectral_radius_period_limit"]["period"]
    return [(caption + ".", fig)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="an ofc margins JSON, or a folder holding *_margins.json")
    ap.add_argument("--out", help="folder for the PNGs (default: beside the JSON)")
    a = ap.parse_args()
    paths = sorted(glob.glob(os.path.join(a.results, "*_margins.json"))) if os.path.isdir(a.results) else [a.results]
    for p in paths:
        out = a.out or os.path.dirname(os.path.abspath(p))
        os.makedirs(out, exist_ok=True)
        stem = os.path.basename(p)[: -len(".json")]
        for caption, fig in make_figures(p):
            name = os.path.join(out, stem + ".png")
            fig.savefig(name, dpi=120)
            plt.close(fig)
            print(name)


if __name__ == "__main__":
    main()
