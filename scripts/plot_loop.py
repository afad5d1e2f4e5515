#!/usr/bin/env python3
"""Figures of an `ofc loop` result (docs/reference/loop.md): per channel the Bode plot of the
loop-at-a-time return ratio L_i with the gain and phase margins marked, its Nyquist plot with -1
and the gain-margin points -1/k, and the singular values of L and S = (I + L)^-1 with the
all-channel mu bound. The CSV is read from beside the JSON (<stem>_loop.json -> <stem>_loop.csv).

    /usr/bin/python3 scripts/plot_loop.py results/loop/<name>_loop.json [--out DIR]

Importable: make_figures(json_path) -> [(caption, matplotlib Figure), ...].
"""
import csv
import json
import math

import figure_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(json_path):
    with open(json_path) as f:
        j = json.load(f)
    stem = json_path[: -len(".json")] if json_path.endswith(".json") else json_path
    with open(stem + ".csv") as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows] for k in rows[0]}
    return j, cols


def make_figures(json_path):
    j, c = read(json_path)
    w = c["w"]
    p = len(j["channels"])
    figs = []
    bode, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
    for i in range(1, p + 1):
        ch = j["channels"][i - 1]
        line, = ax_m.semilogx(w, c[f"Li_db_{i}"], label=f"L_{i}")
        ax_p.semilogx(w, c[f"Li_deg_{i}"], color=line.get_color())
        for k, wk in zip(ch["gain_margin"], ch["gain_margin_frequency"]):
            if k is not None and wk:
                ax_m.plot([wk], [-20 * math.log10(k)], "v", color=line.get_color())
        if ch["phase_margin"] is not None:
            ax_p.plot([ch["phase_margin_frequency"]], [ch["phase_margin"] - 180], "o", color=line.get_color())
    ax_m.axhline(0, color="k", lw=0.6)
    ax_m.set_ylabel("|L_i| [dB]")
    ax_m.legend(fontsize=8)
    for a in range(-720, 361, 180):
        ax_p.axhline(a, color="0.8", lw=0.5)
    ax_p.set_ylabel("arg L_i [deg] (unwrapped)")
    ax_p.set_xlabel("w [rad/s] up to pi/T")
    bode.tight_layout()
    figs.append(("Bode plot of each channel's loop-at-a-time return ratio at the plant input: gain margins (v at -20 log10 k) "
                 "and phase margins (o at PM - 180 deg) marked", bode))
    nyq, ax = plt.subplots(figsize=(5.5, 5.5))
    for i in range(1, p + 1):
        ch = j["channels"][i - 1]
        line, = ax.plot(c[f"Li_re_{i}"], c[f"Li_im_{i}"], label=f"L_{i}")
        for k in ch["gain_margin"]:
            if k is not None:
                ax.plot([-1 / k], [0], "v", color=line.get_color())
    ax.plot([-1], [0], "k+", ms=12)
    t = [2 * math.pi * k / 200 for k in range(201)]
    ax.plot([math.cos(x) for x in t], [math.sin(x) for x in t], color="0.7", lw=0.6)
    ax.set_xlim(-3, 1.5)
    ax.set_ylim(-2.5, 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L_i")
    ax.set_ylabel("Im L_i")
    ax.legend(fontsize=8)
    nyq.tight_layout()
    figs.append(("Nyquist plot (w in (0, pi/T]) of each L_i near -1 (+), the unit circle, the gain-margin points -1/k (v)", nyq))
    sv, ax = plt.subplots(figsize=(7, 4))
    for i in range(1, p + 1):
        ax.loglog(w, c[f"sigma_L_{i}"], color="C0", lw=0.8, label="singular values of L" if i == 1 else None)
        ax.loglog(w, c[f"sigma_S_{i}"], color="C1", lw=0.8, label="singular values of S" if i == 1 else None)
    if not all(math.isnan(x) for x in c["mu_upper"]):
        ax.loglog(w, c["mu_upper"], "k--", lw=0.8, label="mu upper bound of S + (sigma-1)/2 I")
        all_disk = j["all"]["disk"] if j.get("all") else None
        if all_disk:
            ax.plot([all_disk["frequency"]], [1 / all_disk["alpha_lower"]], "ko")
    ax.axhline(1, color="0.6", lw=0.5)
    ax.set_xlabel("w [rad/s]")
    ax.legend(fontsize=8)
    sv.tight_layout()
    figs.append(("Singular values of L and S over frequency, the all-channel mu bound and its peak 1/alpha (o)", sv))
    return figs


if __name__ == "__main__":
    figure_files.main(__doc__.split("\n\n")[0], make_figures)
