#!/usr/bin/env python3
"""The design presets (docs/studies/design.md): `ofc design` on each, then an independent re-check
of every PASS: the written design.json simulated by `ofc simulate` on 8 fresh seeds with the
integrator's tolerances 10x tighter than the design's verification, each requirement re-computed
from the CSV and metrics those runs write (not from the design's own evaluator).

    python3 scripts/design_study.py OFC OUT_DIR [PRESET.json ...]

Prints a Markdown table per preset; exit 1 when a re-check flips a PASS."""
import csv
import json
import math
import os
import resource
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT = ["configs/design_spacecraft.json", "configs/design_arm.json", "configs/design_panda.json"]


def recheck(ofc, design_dir, design_file, work):
    """Each outcome requirement's worst value over 8 fresh seeds at 10x tighter tolerances."""
    scenario = json.load(open(os.path.join(design_dir, "design.json")))
    reqs = json.load(open(design_file))["requirements"]
    # The fresh-seed variants are written beside design.json, so that its robot paths still resolve.
    work = design_dir
    worst = {}
    for seed in range(201, 209):
        sc = json.loads(json.dumps(scenario))
        sc.setdefault("sensor", {})["seed"] = seed
        sim = sc.setdefault("simulation", {})
        sim["rtol"] = sim.get("rtol", 1e-8) / 100  # the verification's x0.1, then 10x tighter
        sim["atol"] = sim.get("atol", 1e-10) / 100
        path = os.path.join(work, f"recheck_seed{seed}.json")
        json.dump(sc, open(path, "w"))
        out = subprocess.run([ofc, "simulate", path, "--csv", path[:-5] + ".csv", "--metrics", path[:-5] + ".metrics.json", "-q"],
                             capture_output=True, text=True)
        if out.returncode == 2:
            sys.exit(f"{path}: {out.stderr}")
        metrics = json.load(open(path[:-5] + ".metrics.json"))
        if metrics["status"] != "ok":
            worst["failed"] = worst.get("failed", 0) + 1
            continue
        rows = list(csv.DictReader(open(path[:-5] + ".csv")))
        p = sum(1 for k in rows[0] if k.startswith("ed_"))
        system = sc["system"]
        # Position components of e_d: none for one rigid body, 3 for an arm in operational space,
        # every joint in joint space (the presets' system types).
        n_pos = {"rigid_body": 0}.get(system["type"], p if system.get("space") == "joint" else 3)
        for k, r in enumerate(reqs):
            kind = r["kind"]
            if kind == "tracking":
                after = r.get("after")
                if after is None:
                    v = metrics[r["metric"]]
                else:
                    part = r["metric"].split("_")[1]
                    cols = [f"ed_{j}" for j in (range(1, n_pos + 1) if part == "pos" else range(n_pos + 1, p + 1))]
                    vals = [math.sqrt(sum(float(row[c]) ** 2 for c in cols)) for row in rows if float(row["t"]) >= after - 1e-12]
                    v = max(vals) if r["metric"].startswith("max_") else math.sqrt(sum(x * x for x in vals) / len(vals))
            elif kind == "torque_limit":
                v = metrics["saturated"]
            elif kind == "chatter":
                v = metrics["chatter"]
            else:
                continue
            worst[k] = max(worst.get(k, -math.inf), v)
    # The linear requirements by the commands they name, on design.json itself (the nominal model).
    for k, r in enumerate(reqs):
        if r["kind"] == "disk_margin":
            out = subprocess.run([ofc, "loop", os.path.join(design_dir, "design.json"), "--json", os.path.join(design_dir, "recheck_loop.json"),
                                  "--skew", str(r.get("skew", 0))], capture_output=True, text=True)
            j = json.load(open(os.path.join(design_dir, "recheck_loop.json")))
            if not j["stable"]:
                worst[k] = 0.0
            elif r.get("channels", "all") == "all":
                worst[k] = j["all"]["disk"]["alpha_lower"]
            else:
                worst[k] = min(c["disk"]["alpha"] for c in j["channels"])
        elif r["kind"] == "certificate":
            out = subprocess.run([ofc, "certify", os.path.join(design_dir, "design.json"), "--linear-only", "--noise-sigmas",
                                  str(r.get("noise_sigmas", 4)), "--json", os.path.join(design_dir, "recheck_cert.json")],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                worst[k] = math.inf
                continue
            j = json.load(open(os.path.join(design_dir, "recheck_cert.json")))
            if "coordinates" not in r:
                worst[k] = j["spectral_radius"]
            else:
                block = {"position": "pos", "attitude": "att", "estimate": "est"}[r["coordinates"]]
                flat = j["ultimate_bound"]["l1"][block]
                flat = [x for b in flat for x in (b if isinstance(b, list) else [b])]
                worst[k] = max(flat)
    return reqs, worst


def main():
    ofc, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    presets = sys.argv[3:] or [os.path.join(ROOT, p) for p in DEFAULT]
    flipped = 0
    for preset in presets:
        name = json.load(open(preset))["name"]
        d = os.path.join(out, name)
        t0 = time.time()
        c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        r = subprocess.run([ofc, "design", preset, "--out", d, "-q", "--jobs", "2"], capture_output=True, text=True,
                           cwd=os.path.dirname(preset))
        seconds = time.time() - t0
        c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
        print(f"## {name}\n\n`ofc design {os.path.relpath(preset, ROOT)} --jobs 2`: exit {r.returncode} in {seconds:.0f} s wall, "
              f"{cpu:.0f} s CPU\n")
        print("```\n" + r.stdout.strip() + "\n```\n")
        if r.returncode == 2:
            print(r.stderr)
            continue
        rows = list(csv.DictReader(open(os.path.join(d, "requirements.csv"))))
        reqs, worst = recheck(ofc, d, preset, d)
        print("| requirement | design's verification | verdict | re-check: 8 fresh seeds, tolerances x0.01 (`ofc loop`/`certify` on design.json) | still |")
        print("|---|---|---|---|---|")
        for k, row in enumerate(rows):
            row["requirement"] = row["requirement"].replace("|", "\\|")  # a Markdown cell
            if k in worst:
                bound = float(row["bound"]) if row["bound"] else float("nan")
                lower = reqs[k]["kind"] == "disk_margin"
                still = "PASS" if (worst[k] >= bound if lower else worst[k] <= bound and not (
                    reqs[k]["kind"] == "certificate" and "coordinates" not in reqs[k] and worst[k] >= 1)) else "FAIL"
                flipped += row["verdict"] == "PASS" and still == "FAIL"
                print(f"| {row['requirement']} | {row['value']} | {row['verdict']} | {worst[k]:.4g} | {still} |")
            else:
                print(f"| {row['requirement']} | {row['value']} | {row['verdict']} | {'failed runs: ' + str(worst.get('failed', 0))} | |")
        print()
    print(f"PASS verdicts flipped by the re-check: {flipped}")
    return 1 if flipped else 0


if __name__ == "__main__":
    sys.exit(main())
