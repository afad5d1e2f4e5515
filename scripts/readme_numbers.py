#!/usr/bin/env python3
"""Regenerates the measured numbers of docs/studies/ (comparison, stability, reference values) from the shipped configs.

Each table there names the section of this script that prints it, e.g.

    python3 scripts/readme_numbers.py comparison --case spacecraft
    python3 scripts/readme_numbers.py check
    python3 scripts/readme_numbers.py check_details
    python3 scripts/readme_numbers.py reference
    python3 scripts/readme_numbers.py formation

Scenario variants (sensor models, seeds, periods) are written under --out, never into configs/;
relative paths inside them (robot files) are rewritten relative to that folder. Runs go in
parallel on all cores (each run is an independent `ofc` process).
"""
import argparse
import concurrent.futures
import copy
import json
import math
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
CASES = {
    "spacecraft": ("spacecraft_output_feedback", "spacecraft_passivity_filter"),
    "manipulator": ("manipulator_output_feedback", "manipulator_passivity_difference"),
}
SENSOR_KINDS = ("quantised_noisy", "noise_only", "exact")
LABEL = {
    "spacecraft_output_feedback": "output feedback (22)+(24)",
    "spacecraft_passivity_filter": "passivity + quaternion filter (tau = 5 ms)",
    "manipulator_output_feedback": "output feedback (22)+(24)",
    "manipulator_passivity_difference": "passivity + difference",
    "quantised_noisy": "quantised + noisy (paper)",
    "noise_only": "noise only",
    "exact": "exact",
}


def load(name, configs):
    with open(os.path.join(configs, name + ".json")) as f:
        return json.load(f)


def rebase_paths(doc, configs, out):
    """Robot files are relative to the config folder: make them relative to `out`."""
    for block in ("system", "controller_model"):
        if isinstance(doc.get(block), dict) and "model" in doc[block]:
            src = os.path.join(configs, doc[block]["model"])
            doc[block]["model"] = os.path.relpath(src, out)
    return doc


def sensor_variant(doc, kind, seed):
    j = copy.deepcopy(doc)
    if kind == "exact":
        j.pop("sensor", None)
    else:
        if kind == "noise_only":
            j["sensor"] = {k: v for k, v in j["sensor"].items() if k not in ("bits", "range")}
        j["sensor"]["seed"] = seed
    return j


class Runner:
    def __init__(self, ofc, configs, out, jobs, progress=False):
        self.ofc, self.configs, self.out, self.jobs, self.progress = ofc, configs, out, jobs, progress
        os.makedirs(out, exist_ok=True)

    def write(self, doc, name):
        doc = rebase_paths(copy.deepcopy(doc), self.configs, self.out)
        doc["name"] = name
        path = os.path.join(self.out, name + ".json")
        with open(path, "w") as f:
            json.dump(doc, f, indent=2)
        return path

    def simulate(self, doc, name):
        path = self.write(doc, name)
        metrics = os.path.join(self.out, name + ".metrics.json")
        r = subprocess.run([self.ofc, "simulate", path, "--csv", os.path.join(self.out, name + ".csv"),
                            "--metrics", metrics, "-q"], capture_output=True, text=True)
        if r.returncode == 2:
            raise SystemExit(f"{name}: {r.stderr.strip()}")
        with open(metrics) as f:
            return json.load(f)

    def check(self, doc, name):
        path = self.write(doc, name)
        out = os.path.join(self.out, name + ".check.json")
        r = subprocess.run([self.ofc, "check", path, "--json", out], capture_output=True, text=True)
        if r.returncode == 2:
            raise SystemExit(f"{name}: {r.stderr.strip()}")
        with open(out) as f:
            return json.load(f)

    def map(self, fn, items):
        """fn(*item) for each item, in order; with --progress a line on stderr every 5 s."""
        with concurrent.futures.ThreadPoolExecutor(self.jobs) as ex:
            futures = [ex.submit(fn, *a) for a in items]
            t0 = last = time.monotonic()
            for k, _ in enumerate(concurrent.futures.as_completed(futures), 1):
                if self.progress and (time.monotonic() - last >= 5 or k == len(futures)):
                    last = time.monotonic()
                    print(f"readme_numbers: {k}/{len(futures)} runs, {last - t0:.0f} s", file=sys.stderr, flush=True)
            return [f.result() for f in futures]


def fmt(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    return f"{x:.{digits}g}"


def comparison(run, case, seeds):
    """Both schemes under three sensor models; noisy ones over `seeds` (mean, and the spread)."""
    jobs = []
    for name in CASES[case]:
        base = load(name, run.configs)
        for kind in SENSOR_KINDS:
            for seed in (seeds if kind != "exact" else seeds[:1]):
                jobs.append((name, kind, seed, base))
    results = run.map(lambda name, kind, seed, base: (name, kind, seed, run.simulate(
        sensor_variant(base, kind, seed), f"{name}__{kind}__seed{seed}")), jobs)
    by = {}
    for name, kind, seed, m in results:
        by.setdefault((name, kind), []).append(m)
    s = comparison_summary(by, case)
    keys = s["keys"]
    print(f"\n{case}: mean over seeds {seeds[0]}-{seeds[-1]} for the noisy sensors (one run for exact sensors)\n")
    print("| controller | sensor | " + " | ".join(keys) + " | chatter min-max | status |")
    print("|---|---|" + "---|" * len(keys) + "---|---|")
    for r in s["rows"]:
        print(f"| {LABEL[r['name']]} | {LABEL[r['kind']]} | " + " | ".join(fmt(r["mean"][k]) for k in keys) +
              f" | {fmt(r['chatter_min'])}-{fmt(r['chatter_max'])} | {', '.join(r['statuses'])} |")
    print()
    for kind, ratios in s["ratios"]:
        line = f"- {LABEL[kind]}: chatter baseline / output feedback = {ratios['chatter']:.3g}"
        for k in ("rms_pos", "rms_att"):
            if k in ratios:
                line += f", {k} baseline / output feedback = {ratios[k]:.3g}"
        print(line)
    if s["per_seed"] and len(s["per_seed"]) > 1:
        print(f"- per-seed chatter ratio with the paper's sensor: {min(s['per_seed']):.3g} to {max(s['per_seed']):.3g}")


def comparison_summary(by, case):
    """The comparison tables from metrics: by[(scenario name, sensor kind)] = list of metrics
    dicts, one per seed in seed order. Returns keys, rows (means over seeds, the chatter range,
    the statuses), the baseline / output feedback ratios of the means per sensor kind, and the
    per-seed chatter ratios with the paper's sensor (seeds present for both schemes)."""
    of, baseline = CASES[case]
    first = by[(of, SENSOR_KINDS[0])][0]
    keys = [k for k in ("rms_pos", "max_pos", "rms_att", "max_att", "final_att", "chatter") if k in first]
    rows, mean = [], {}
    for name in CASES[case]:
        for kind in SENSOR_KINDS:
            ms = by.get((name, kind))
            if not ms:
                continue
            row = {k: statistics.fmean(m[k] for m in ms) for k in keys}
            mean[(name, kind)] = row
            ch = [m["chatter"] for m in ms]
            rows.append({"name": name, "kind": kind, "mean": row, "runs": len(ms), "chatter_min": min(ch),
                         "chatter_max": max(ch), "statuses": sorted({m["status"] for m in ms})})
    ratios = []
    for kind in SENSOR_KINDS:
        if (of, kind) in mean and (baseline, kind) in mean:
            a, b = mean[(of, kind)], mean[(baseline, kind)]
            ratios.append((kind, {k: b[k] / a[k] for k in ("chatter", "rms_pos", "rms_att") if k in a}))
    qa, qb = by.get((of, "quantised_noisy"), []), by.get((baseline, "quantised_noisy"), [])
    per_seed = [b["chatter"] / a["chatter"] for a, b in zip(qa, qb)] if len(qa) == len(qb) else []
    return {"keys": keys, "rows": rows, "ratios": ratios, "per_seed": per_seed}


def radius_at(run, doc, name, T):
    j = copy.deepcopy(doc)
    j["sampling"]["period"] = T
    r = run.check(j, f"{name}__T{T * 1e3:.4f}ms")
    return r["linearisation"]["sampled"]["spectral_radius"]


def crossing(run, doc, name, lo, hi):
    """Bisection on T (0.05 ms resolution) for the sampled spectral radius crossing 1 in [lo, hi]."""
    while hi - lo > 5e-5:
        mid = 0.5 * (lo + hi)
        if radius_at(run, doc, name, mid) < 1:
            lo = mid
        else:
            hi = mid
    return lo, hi


def check(run):
    """`ofc check` on the output-feedback configs, and the sampling period where the sampled
    spectral radius crosses 1 (bisection on T, 0.05 ms resolution)."""
    print("\n| scenario | rho_max | binding | Omega radius / norm zeta(0) | linearised rate [1/s] | spectral radius at T |")
    print("|---|---|---|---|---|---|")
    for name in ("spacecraft_output_feedback", "manipulator_output_feedback"):
        r = run.check(load(name, run.configs), name + "__check")
        lin = r["linearisation"]
        rho = r["rho_max"]
        inside = "inside" if r["initial_inside"] else "outside"
        region = (f"{fmt(r['omega_radius'])} / {fmt(r['initial_norm'])}: {inside}" if rho is not None else "-")
        print(f"| `{name}` | {fmt(rho, 7) if rho is not None else 'none'} | {r['binding']} | {region} | "
              f"{fmt(lin['max_real_part'])} | {lin['sampled']['spectral_radius']:.6g} "
              f"(T = {lin['sampled']['period'] * 1e3:g} ms) |")
    doc = load("spacecraft_output_feedback", run.configs)
    print("\nspacecraft_output_feedback, sampled spectral radius against T:")
    periods = [0.005, 0.010, 0.015, 0.020, 0.025]
    radii = run.map(lambda T: radius_at(run, doc, "spacecraft_output_feedback", T), [(T,) for T in periods])
    for T, rad in zip(periods, radii):
        print(f"- T = {T * 1e3:g} ms: {rad:.7g} ({'stable' if rad < 1 else 'NOT stable'})")
    lo, hi = crossing(run, doc, "spacecraft_output_feedback", 0.010, 0.025)
    print(f"- the radius crosses 1 between T = {lo * 1e3:.2f} and {hi * 1e3:.2f} ms")
    exact = copy.deepcopy(doc)
    exact.pop("controller_model")
    lo, hi = crossing(run, exact, "spacecraft_exact_model", 0.010, 0.040)
    print(f"- with an exact controller model instead: crosses 1 between {lo * 1e3:.2f} and {hi * 1e3:.2f} ms")
    slow = copy.deepcopy(doc)
    slow["sampling"]["period"] = 0.020
    slow["simulation"]["t_final"] = 10.0
    m = run.simulate(slow, "spacecraft_output_feedback__T20ms_10s")
    print(f"- a 10 s run at T = 20 ms: status {m['status']}, final_att {fmt(m.get('final_att'))}, "
          f"max_att {fmt(m['max_att'])}")


def check_details(run):
    """The arm's bounds and (B12) in the limit rho -> 0, its rate without plant friction, and
    the gains `check --synthesize --rho 0.5` proposes for the spacecraft."""
    arm = load("manipulator_output_feedback", run.configs)
    r = run.check(arm, "manipulator_output_feedback__check")
    b = r["bounds"]
    print(f"\n- arm bounds ({b['method']}, {b['poses']} poses): M_m = {fmt(b['M_m'])}, M_M = {fmt(b['M_M'])}, "
          f"C_M = {fmt(b['C_M'])}; (B12) as rho -> 0: k_vm = {fmt(r['B12']['lhs'])} > {fmt(r['B12']['rhs'])}?"
          f" {r['B12']['holds']}; (B13) {r['B13']['holds']}, (B14) {r['B14']['holds']}")
    nofric = copy.deepcopy(arm)
    nofric["system"]["friction"] = "none"
    r2 = run.check(nofric, "manipulator_output_feedback__nofriction__check")
    print(f"- arm linearised rate: {fmt(r['linearisation']['max_real_part'])} 1/s with the plant's friction "
          f"(unknown to the controller), {fmt(r2['linearisation']['max_real_part'])} 1/s with `friction: \"none\"`")
    sc = run.write(load("spacecraft_output_feedback", run.configs), "spacecraft_output_feedback__synth")
    out = os.path.join(run.out, "spacecraft_synthesized.json")
    p = subprocess.run([run.ofc, "check", sc, "--synthesize", "--rho", "0.5", "--out", out], capture_output=True, text=True)
    factors = [l.strip() for l in p.stdout.splitlines() if l.strip().startswith(("K_p x", "K_v x", "L_p x", "L_v x"))]
    rate = [l for l in p.stdout.splitlines() if "max Re(eig)" in l]
    print(f"- spacecraft, --synthesize --rho 0.5: {'; '.join(factors)}; its {rate[-1].strip() if rate else ''}")


def reference(run):
    """ofc against the independent implementation's noise-free cases (tests/data/reference_values)."""
    ref_dir = os.path.join(ROOT, "tests", "data", "reference_values")
    with open(os.path.join(ref_dir, "values.json")) as f:
        values = json.load(f)
    print("\n| case | max abs error e_d, e_e | max abs error u, tau / max abs u | metric max rel. error |\n|---|---|---|---|")
    for name, ref in values.items():
        csv = os.path.join(run.out, name + ".csv")
        scen = os.path.join(ref_dir, ref["scenario"])
        metrics = os.path.join(run.out, name + ".metrics.json")
        subprocess.run([run.ofc, "simulate", scen, "--csv", csv, "--metrics", metrics, "-q"], check=True)
        with open(csv) as f:
            lines = [l for l in f.read().splitlines() if not l.startswith("#")]
        cols = lines[0].split(",")
        rows = [list(map(float, l.split(","))) for l in lines[1:]]
        by_t = {round(r[0], 9): r for r in rows}
        e_err = u_err = u_max = 0.0
        for row in ref["rows"]:
            ours = by_t[round(row["t"], 9)]
            for k, v in row.items():
                if k.startswith(("u_", "tau_")):
                    u_max = max(u_max, abs(v))
        for row in ref["rows"]:
            ours = by_t[round(row["t"], 9)]
            for k, v in row.items():
                d = abs(ours[cols.index(k)] - v)
                if k.startswith(("ed_", "ee_")):
                    e_err = max(e_err, d)
                elif k.startswith(("u_", "tau_")):
                    u_err = max(u_err, d)
        with open(metrics) as f:
            m = json.load(f)
        rel = max(abs(m[k] - v) / max(abs(v), 1e-300) for k, v in ref["metrics"].items())
        print(f"| `{name}` | {e_err:.2g} | {u_err / u_max:.2g} (of {u_max:.3g}) | {rel:.2g} |")


def formation(run):
    print("\n| scenario | rms_pos [m] | rms_att | chatter | status |\n|---|---|---|---|---|")
    names = ("formation_two_spacecraft", "formation_two_spacecraft_passivity_filter")
    res = run.map(lambda n: run.simulate(load(n, run.configs), n), [(n,) for n in names])
    for n, m in zip(names, res):
        print(f"| `{n}` | {fmt(m['rms_pos'])} | {fmt(m['rms_att'])} | {fmt(m['chatter'])} | {m['status']} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("section", choices=("comparison", "check", "check_details", "reference", "formation", "all"))
    ap.add_argument("--case", choices=sorted(CASES), action="append")
    ap.add_argument("--seeds", default="1-8", help="noise seeds of the comparison, e.g. 1-8 or 1,3")
    ap.add_argument("--ofc", default=os.path.join(ROOT, "build", "ofc"))
    ap.add_argument("--configs", default=os.path.join(ROOT, "configs"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "readme"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--progress", action="store_true", help="a line on stderr every 5 s while runs go on")
    args = ap.parse_args()
    if "-" in args.seeds:
        a, b = args.seeds.split("-")
        seeds = list(range(int(a), int(b) + 1))
    else:
        seeds = [int(s) for s in args.seeds.split(",")]
    run = Runner(args.ofc, args.configs, args.out, args.jobs, args.progress)
    if args.section in ("comparison", "all"):
        for case in args.case or ("spacecraft", "manipulator"):
            comparison(run, case, seeds)
    if args.section in ("check", "all"):
        check(run)
    if args.section in ("check_details", "all"):
        check_details(run)
    if args.section in ("reference", "all"):
        reference(run)
    if args.section in ("formation", "all"):
        formation(run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
