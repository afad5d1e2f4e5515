#!/usr/bin/env python3
"""Figures and table of an `ofc certify` result (docs/reference/certify.md) beside a simulated run
at rest: for each error coordinate the deviation |e_j(t) - e_j*| from the certified fixed point
over the run's rest (t >= rest_time) with the l1 bound b_j drawn beside it. The run is the CSV
beside the JSON (<stem>_certify.json -> <stem>_certify_rest.csv, `ofc simulate --csv` of the same
scenario with its real sensor: scripts/certificate_study.sh writes both); without it, the table
has the bounds only.

    /usr/bin/python3 scripts/plot_certify.py results/certificate/<name>_certify.json [--out DIR]

Importable: make_figures(json_path) -> [(caption, matplotlib Figure), ...], and
rest_deviation(json_path) -> per coordinate (name, bound, ellipsoid bound, simulated max or None).
"""
import csv
import json
import os

import figure_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def coordinates(j):
    """(name, l1 bound, ellipsoid bound, offset e*, csv column) in the certificate's order: the
    positions x~_d, the attitudes eps~_d per body (the log's ed_ columns, in that order), then the
    estimate errors e_e (ee_)."""
    l1, el, off = j["ultimate_bound"]["l1"], j["ultimate_bound"]["ellipsoid"], j["fixed_point_errors"]
    out = []
    for k, b in enumerate(l1.get("pos", [])):
        out.append((f"x~_d,{k + 1}", b, el["pos"][k], off["pos"][k], f"ed_{k + 1}"))
    n = len(out)
    for body, bs in enumerate(l1.get("att", [])):
        for k, b in enumerate(bs):
            out.append((f"eps~_d,{k + 1} (body {body + 1})", b, el["att"][body][k], off["att"][body][k], f"ed_{n + 3 * body + k + 1}"))
    for k, b in enumerate(l1.get("est", [])):
        out.append((f"e_e,{k + 1}", b, el["est"][k], off["est"][k], f"ee_{k + 1}"))
    return out


def rest_run(json_path, j):
    """(t, {column: values}) of the run's rows with t >= rest_time, or None without the CSV."""
    stem = json_path[: -len(".json")] if json_path.endswith(".json") else json_path
    path = stem + "_rest.csv"
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if float(r["t"]) >= j["rest_time"]]
    if not rows:
        return None
    return [float(r["t"]) for r in rows], {k: [float(r[k]) for r in rows] for k in rows[0] if k != "t"}


def rest_deviation(json_path):
    with open(json_path) as f:
        j = json.load(f)
    run = rest_run(json_path, j)
    out = []
    for name, b, e, off, col in coordinates(j):
        sim = max(abs(v - off) for v in run[1][col]) if run and col in run[1] else None
        out.append((name, b, e, sim))
    return out


def make_figures(json_path):
    with open(json_path) as f:
        j = json.load(f)
    run = rest_run(json_path, j)
    if run is None:
        return []
    t, cols = run
    coords = [c for c in coordinates(j) if c[4] in cols]
    fig, axes = plt.subplots(len(coords), 1, sharex=True, figsize=(7, 1.3 * len(coords) + 1), squeeze=False)
    for ax, (name, b, _, off, col) in zip(axes[:, 0], coords):
        ax.plot(t, [abs(v - off) for v in cols[col]], lw=0.7, label="|e - e*| simulated")
        ax.axhline(b, color="C3", lw=1.0, label="l1 bound b")
        ax.set_ylim(0, 1.15 * max(b, max(abs(v - off) for v in cols[col])))
        ax.set_ylabel(name, fontsize=7)
        ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t [s] (from rest_time, the end of the motion)")
    fig.tight_layout()
    caption = ("Each error coordinate's deviation from the certified fixed point in a simulated run at rest (real sensor: "
               "noise and quantiser), with the l1 ultimate bound (red). The bound holds from the fixed point; the decay of "
               "the motion's transient just after rest_time is not part of it. Certified: the quantiser's error always, the "
               "noise up to K sigma per sample and channel (probability noise_probability each); not saturation, not the motion.")
    return [(caption, fig)]


def print_table(json_path):
    for name, b, e, sim in rest_deviation(json_path):
        print(f"{name:24s} l1 {b:.4g}  ellipsoid {e:.4g}  simulated at rest {'-' if sim is None else f'{sim:.4g}'}")


if __name__ == "__main__":
    figure_files.main(__doc__.split("\n\n")[0], make_figures, print_table)
