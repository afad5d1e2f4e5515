#!/usr/bin/env python3
"""The paper's comparison (Sec. IV) under three sensor models.

For each case study, the output-feedback scheme and its full-state baseline run with
(a) the paper's sensor: quantisation plus white noise, (b) the noise only, (c) exact sensors.
Scenario variants are written next to the results (never into configs/), each run's metrics are
collected into one CSV per case study, and a Markdown table is printed.
"""
import argparse
import copy
import json
import os
import subprocess
import sys

CASES = {
    "spacecraft": ["spacecraft_output_feedback", "spacecraft_passivity_filter"],
    "manipulator": ["manipulator_output_feedback", "manipulator_passivity_difference"],
}
SENSORS = {
    "quantised_noisy": lambda s: s,
    "noise_only": lambda s: {k: v for k, v in s.items() if k not in ("bits", "range")},
    "exact": None,
}


def variant(base, config_dir, sensor_kind):
    j = copy.deepcopy(base)
    if j["system"].get("model"):  # robot file: resolve against the original folder
        j["system"]["model"] = os.path.abspath(os.path.join(config_dir, j["system"]["model"]))
    rule = SENSORS[sensor_kind]
    if rule is None:
        j.pop("sensor", None)
    else:
        j["sensor"] = rule(j["sensor"])
    j["name"] = f'{base["name"]}__{sensor_kind}'
    return j


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--ofc", default="build/ofc")
    ap.add_argument("--configs", default="configs")
    ap.add_argument("--out", default="results/comparison")
    ap.add_argument("--case", choices=sorted(CASES), action="append")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    failed = False
    for case in args.case or sorted(CASES, reverse=True):
        rows = []
        for name in CASES[case]:
            path = os.path.join(args.configs, name + ".json")
            with open(path) as f:
                base = json.load(f)
            for kind in SENSORS:
                j = variant(base, args.configs, kind)
                scen = os.path.join(args.out, j["name"] + ".json")
                with open(scen, "w") as f:
                    json.dump(j, f, indent=2)
                metrics = os.path.join(args.out, j["name"] + ".metrics.json")
                r = subprocess.run([args.ofc, "simulate", scen, "--csv", os.path.join(args.out, j["name"] + ".csv"),
                                    "--metrics", metrics, "-q"], capture_output=True, text=True)
                if r.returncode == 2 or not os.path.exists(metrics):
                    sys.stderr.write(r.stderr)
                    failed = True
                    continue
                with open(metrics) as f:
                    m = json.load(f)
                rows.append({"controller": name, "sensor": kind, **m})
        keys = ["controller", "sensor"] + [k for k in ("rms_pos", "max_pos", "rms_att", "max_att", "chatter", "status")
                                           if any(k in r for r in rows)]
        with open(os.path.join(args.out, case + ".csv"), "w") as f:
            f.write(",".join(keys) + "\n")
            for r in rows:
                f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
        print(f"\n{case}: " + " | ".join(keys))
        print("|" + "|".join("---" for _ in keys) + "|")
        for r in rows:
            print("| " + " | ".join(f"{r[k]:.4g}" if isinstance(r.get(k), float) else str(r.get(k, "")) for k in keys) + " |")
        by = {(r["controller"], r["sensor"]): r for r in rows}
        of, base = CASES[case]
        for kind in SENSORS:
            if (of, kind) in by and (base, kind) in by and by[(of, kind)]["chatter"] > 0:
                print(f"chatter ratio baseline / output feedback, {kind}: "
                      f"{by[(base, kind)]['chatter'] / by[(of, kind)]['chatter']:.3g}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
