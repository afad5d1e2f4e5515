#!/usr/bin/env python3
"""Joint-space tracking of the 7-joint Panda (docs/studies/joint_space.md).

Runs the two presets, configs/panda_joint_output_feedback.json (law (22) + observer (24)) and
configs/panda_joint_passivity_difference.json (the baseline (42) fed with differenced joints), over
sensor seeds 1..N with ofc.simulate, and ofc.check on the output-feedback preset (Theorem 1's
bounds in joint space) and on the same arm, gains and motion in continuous time. Prints markdown
tables: per preset the mean, min and max over the seeds of rms_pos [rad], max_pos [rad],
final_pos [rad] and chatter [N m]; then check's bounds, rho_max and the sampled spectral radius.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/joint_space_study.py [--seeds N]
(the Python module, docs/python.md; the numbers are those of `ofc simulate --metrics` and
`ofc check --json`, bit for bit).
"""
import argparse
import json
import os

import ofc

CONFIGS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "configs")
PRESETS = ["panda_joint_output_feedback.json", "panda_joint_passivity_difference.json"]
METRICS = ["rms_pos", "max_pos", "final_pos", "chatter"]


def load(config):
    with open(os.path.join(CONFIGS, config)) as f:
        return json.load(f)  # its robot file resolves against configs/ (base_dir below)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=4)
    a = ap.parse_args()
    print("| preset | " + " | ".join(f"{m} mean [min, max]" for m in METRICS) + " | status |")
    print("|---|" + "---|" * (len(METRICS) + 1))
    for preset in PRESETS:
        rows = []
        for seed in range(1, a.seeds + 1):
            doc = load(preset)
            doc["sensor"]["seed"] = seed
            rows.append(ofc.simulate(doc, base_dir=CONFIGS)["metrics"])
        cells = []
        for m in METRICS:
            v = [r[m] for r in rows]
            cells.append(f"{sum(v) / len(v):.3g} [{min(v):.3g}, {max(v):.3g}]")
        status = ",".join(sorted({r["status"] for r in rows}))
        print(f"| {preset[:-5]} | " + " | ".join(cells) + f" | {status} |")
    print()
    for label, continuous in (("sampled, T = 1 ms, 16-bit encoders", False), ("continuous time, exact measurements", True)):
        doc = load(PRESETS[0])
        if continuous:
            doc["sampling"]["period"] = 0.0
            del doc["sensor"]
        c = ofc.check(doc, base_dir=CONFIGS)  # conditions_hold false: (B11)-(B14) fail at every rho
        b = c["bounds"]
        lin = c.get("linearisation", {})
        sampled = lin.get("sampled", {}) if isinstance(lin, dict) else {}
        print(f"check ({label}): M_m = {b['M_m']:.4g}, M_M = {b['M_M']:.4g}, C_M = {b['C_M']:.4g}, "
              f"v_dM = {b['v_dM']:.4g} ({b['poses']} poses); rho_max = {c['rho_max']}, binding {c['binding']}; "
              f"max real part {lin.get('max_real_part')}, spectral radius {sampled.get('spectral_radius')}")
        print("  at rho = %s: " % c["rho"] + "; ".join(
            f"{k} lhs {c[k]['lhs']:.4g} rhs {c[k]['rhs']:.4g}" for k in ("B11", "B12", "B13", "B14")))


if __name__ == "__main__":
    main()
