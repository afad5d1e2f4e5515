#!/usr/bin/env python3
"""Predicted against simulated chatter (docs/studies/prediction.md).

For each case (a config, or a config with noise only / quantiser only, or a gain of the
spacecraft's grid) and each seed: `ofc check --json` gives the prediction at rest at the end of
the motion (`predicted.end.chatter`), `ofc simulate` the logged command, from which the chatter
sqrt(mean ||c_k - c_k-1||^2) is computed over two windows: during the motion (from 0.3 s, after
the initial transient, to the end of the motion) and at rest (after it); and the whole run's
chatter (the `chatter` metric) against the time-varying prediction along the run
(`predicted.motion.chatter`). The chatter is of the actuator command: tau for the arm, u for the
free bodies.

Usage: python3 scripts/prediction_study.py BUILD/ofc [--seeds N] [--out FILE.csv]
Prints one line per case: predicted, the simulated mean over seeds per window, the relative error
(predicted / simulated - 1) of each seed's window: its mean, min and max.
"""
import argparse
import copy
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(config):
    path = os.path.join(ROOT, "configs", config)
    with open(path) as f:
        doc = json.load(f)
    base = os.path.dirname(path)
    if isinstance(doc["system"].get("model"), str):  # robot file: absolute, the scenario moves
        doc["system"]["model"] = os.path.join(base, doc["system"]["model"])
    cm = doc.get("controller_model")
    if isinstance(cm, dict) and isinstance(cm.get("model"), str):
        cm["model"] = os.path.join(base, cm["model"])
    return doc


def chatter(csv_path, t0, t1):
    with open(csv_path) as f:
        rows = csv.DictReader(f)
        names = rows.fieldnames
        cols = [c for c in names if c.startswith("tau_")] or [c for c in names if c.startswith("u_")]
        s, n, prev = 0.0, 0, None
        for r in rows:
            t = float(r["t"])
            c = [float(r[k]) for k in cols]
            if prev is not None and t0 <= t <= t1:
                s += sum((a - b) ** 2 for a, b in zip(c, prev))
                n += 1
            prev = c
    return math.sqrt(s / n)


def run(ofc, doc, tmp, tag):
    sc = os.path.join(tmp, tag + ".json")
    with open(sc, "w") as f:
        json.dump(doc, f)
    subprocess.run([ofc, "check", sc, "--json", sc + ".check"], check=False, stdout=subprocess.DEVNULL)
    with open(sc + ".check") as f:
        predicted = json.load(f)["predicted"]
    subprocess.run([ofc, "simulate", sc, "--csv", sc + ".csv", "-q"], check=True)
    return predicted, sc + ".csv"


def cases():
    sc, arm = load("spacecraft_output_feedback.json"), load("manipulator_output_feedback.json")
    out = [("spacecraft", sc), ("arm", arm)]
    for name, base in (("spacecraft", sc), ("arm", arm)):
        noise = copy.deepcopy(base)
        noise["sensor"].pop("bits", None)
        out.append((name + " noise only", noise))
        quant = copy.deepcopy(base)
        quant["sensor"]["noise_power"] = 0.0
        out.append((name + " quantiser only", quant))
    for kp in (0.5, 1.0, 2.0):  # a gain grid on the spacecraft: Kp, Lp and Kv, Lv scaled
        for kv in (0.5, 1.0, 2.0):
            if kp == 1.0 and kv == 1.0:
                continue
            g = copy.deepcopy(sc)
            c = g["controller"]
            c["Kp"] *= kp
            c["Lp"] *= kp
            c["Kv"] *= kv
            c["Lv"] *= kv
            out.append((f"spacecraft Kp,Lp x{kp} Kv,Lv x{kv}", g))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ofc")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--out", default="")
    a = ap.parse_args()
    ofc = os.path.abspath(a.ofc)
    table = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, doc in cases():
            duration, t_final = doc["trajectory"]["duration"], doc["simulation"]["t_final"]
            pred, sims = None, {"motion": [], "rest": [], "run": []}
            for seed in range(1, a.seeds + 1):
                d = copy.deepcopy(doc)
                d["sensor"]["seed"] = seed
                p, path = run(ofc, d, tmp, "case")
                if "end" not in p:
                    print(f"{name}: no prediction ({p})")
                    break
                pred = p
                sims["motion"].append(chatter(path, 0.3, duration))
                sims["rest"].append(chatter(path, duration, t_final))
                sims["run"].append(chatter(path, 0.0, t_final))
            if pred is None:
                continue
            c = pred["end"]["chatter"]
            row = {"case": name, "predicted": c, "predicted_run": pred.get("motion", {}).get("chatter", ""),
                   "levels_per_sample": pred["levels_per_sample"]}
            line = f"{name:38s} predicted {c:8.4f}  levels/sample {pred['levels_per_sample'] or 0:6.3f}"
            windows = ("motion", "rest", "run") if "chatter" in pred.get("motion", {}) else ("motion", "rest")
            for w in windows:
                s = sims[w]
                ref = pred["motion"]["chatter"] if w == "run" else c
                err = [ref / x - 1 for x in s]
                row.update({f"sim_{w}": sum(s) / len(s), f"err_{w}_mean": sum(err) / len(err),
                            f"err_{w}_min": min(err), f"err_{w}_max": max(err)})
                line += (f" | {w}:" + (f" pred {ref:7.4f}," if w == "run" else "") + f" sim {sum(s) / len(s):8.4f}, error {100 * sum(err) / len(err):+6.1f}% "
                         f"[{100 * min(err):+6.1f}, {100 * max(err):+6.1f}]")
            print(line, flush=True)
            table.append(row)
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(table[0].keys()), restval="")
            w.writeheader()
            w.writerows(table)


if __name__ == "__main__":
    sys.exit(main())
