#!/usr/bin/env python3
"""Prints the numbers of docs/studies/region_margins.md ("Measured") from the files
scripts/region_study.sh writes (results/region/ by default).

    /usr/bin/python3 scripts/region_numbers.py [results/region]
"""
import csv
import json
import os
import re
import sys


def g(x, digits=3):
    return "—" if x is None else ("%.*g" % (digits, x))


def region(path):
    j = json.load(open(path))
    rows = list(csv.DictReader(open(os.path.join(os.path.dirname(path), j["csv"]))))
    capped = sum(r["capped"] == "1" for r in rows)
    reasons = {}
    for r in rows:
        if r["capped"] != "1":
            # "at <scale>: <why>", numbers blanked so that like failures count together
            why = r["reason"].split(": ", 1)[-1]
            key = re.sub(r"[-+]?\d[\d.e+-]*", "#", why).split(" (")[0]
            reasons[key] = reasons.get(key, 0) + 1
    t = j["theorem_radius"]
    print("region %s: %d directions (seed %s), tolerance %g at t_final %g s, resolution %g, scales %g..%g" %
          (j["name"], j["directions"], j["seed"], j["tolerance"], j["t_final"], j["resolution"], j["min_scale"], j["max_scale"]))
    print("  radius min %s median %s max %s; capped %d of %d; theorem radius %s (rho %s); ||zeta(0)|| of the scenario %s" %
          (g(j["min"]), g(j["median"]), g(j["max"]), capped, len(rows), g(t), g(j["rho"]), g(j["initial_norm"])))
    if t:
        print("  min / theorem %s, median / theorem %s, max / theorem %s" % (g(j["min"] / t), g(j["median"] / t), g(j["max"] / t)))
    print("  first failure of the uncapped directions: %s" % ", ".join("%s x%d" % kv for kv in sorted(reasons.items())))
    if j.get("slice"):
        s = list(csv.DictReader(open(os.path.join(os.path.dirname(path), j["slice"]["csv"]))))
        rs = [float(r["radius"]) for r in s]
        print("  slice %s: %d directions, radius min %s max %s%s" % (" x ".join(j["slice"]["labels"]), len(rs), g(min(rs)), g(max(rs)),
              "; max / theorem %s" % g(max(rs) / t) if t else ""))
        for r in s:
            print("    angle %.4g: radius %s" % (float(r["angle"]), g(float(r["radius"]))))


def margins(path):
    j = json.load(open(path))
    n = j["nominal"]
    print("margins %s: nominal rms_pos %s rms_att %s; bound %gx, seeds %s, resolution %g" %
          (j["name"], g(n["rms_pos"]), g(n["rms_att"]), j["rms_factor"], j["seeds"], j["resolution"]))
    for r in j["table"]:
        print("  %-12s %-5s nominal %-9s limit %-9s %s %s" % (r["stress"], r["direction"], g(r["nominal"]), g(r["limit"]),
              "bound hit:" if r["bound_hit"] else "not reached:", r["reason"]))
    s = j.get("spectral_radius_period_limit")
    if s:
        print("  linearised spectral radius %s at the nominal T; crosses 1 between %.5g and %.5g s" %
              (g(s["spectral_radius_at_nominal"], 6), s["lo"], s["hi"]))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "results/region"
    for name in ("spacecraft_output_feedback", "manipulator_output_feedback"):
        for kind, fn in (("region", region), ("margins", margins)):
            p = os.path.join(out, "%s_%s.json" % (name, kind))
            if os.path.exists(p):
                fn(p)
            else:
                print("%s: missing (run scripts/region_study.sh)" % p)


if __name__ == "__main__":
    main()
