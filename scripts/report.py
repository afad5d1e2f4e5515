#!/usr/bin/env python3
"""One self-contained HTML report of a results folder (docs/report.md).

    /usr/bin/python3 scripts/report.py RESULTS_DIR [--out FILE] [--configs DIR] [--ofc BINARY]

Reads what `ofc simulate`, `check`, `sweep`, `tune`, `region` and `margins` wrote into RESULTS_DIR
(and RESULTS_DIR/comparison/, RESULTS_DIR/sweeps/) and writes FILE (default RESULTS_DIR/report.html):
figures as data-URI PNGs drawn by the plot scripts' importable functions, tables of the metrics,
no network access and no script. Each part appears only where its files exist; the others are
listed as missing. Provenance: the ofc version each result file records, the scenario file of each
run (RESULTS_DIR/<name>.json, RESULTS_DIR/comparison/<name>.json, else --configs/<name>.json,
found by the scenario's name) with its seed and settings. Numbers are printed to 4 significant
digits; every metrics cell carries data-src="FILE#KEY" naming the file and key it came from.
The file is written atomically (temporary file, then rename). Exit 2 for a missing RESULTS_DIR.
"""
import argparse
import base64
import glob
import importlib.util
import io
import json
import math
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import plot_results  # noqa: E402
import plot_sweep  # noqa: E402
import plot_tune  # noqa: E402
import readme_numbers  # noqa: E402

try:
    import jinja2
except ImportError:  # Debian python3-jinja2 (scripts/install_deps.sh)
    sys.exit("report.py: error: jinja2 is missing: apt-get install python3-jinja2 (scripts/install_deps.sh)")

# saturated and chatter_applied exist only for a scenario with an `actuator` block.
METRIC_KEYS = ("rms_pos", "max_pos", "final_pos", "rms_att", "max_att", "final_att", "chatter", "saturated", "chatter_applied")
UNITS = {"rms_pos": "m", "max_pos": "m", "final_pos": "m", "rms_att": "-", "max_att": "-", "final_att": "-",
         "saturated": "fraction of samples clamped"}


def chatter_unit(cols, n):
    """Chatter is the RMS increment of the actuator command per sample (docs/reference/outputs.md)."""
    if cols is not None and "tau_1" in cols:
        return "N m per sample (joint torques tau)"
    return "N m per sample (moment u)" if n == 0 else "per sample, force [N] and moment [N m] together"


def fmt(x):
    """4 significant digits; what the browser test reads back."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return f"{x:.4g}" if math.isfinite(x) else str(x)
    return str(x)


def figure_uri(fig, dpi=100):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def load_json(path):
    with open(path) as f:
        return json.load(f)


def rel(path, results):
    return os.path.relpath(path, results)


class Report:
    def __init__(self, results, configs):
        self.results, self.configs = results, configs
        self.missing = []     # (part, why)
        self.problems = []    # files that could not be read
        self.provenance = []  # (file, what, version)

    def note_version(self, path, what, version):
        self.provenance.append({"file": rel(path, self.results), "what": what, "version": version or "not recorded"})

    def scenario_for(self, name):
        for d in (self.results, os.path.join(self.results, "comparison"), self.configs):
            p = os.path.join(d, name + ".json")
            if os.path.isfile(p):
                try:
                    doc = load_json(p)
                except ValueError:
                    continue
                if isinstance(doc, dict) and doc.get("name", name) == name:
                    return p, doc
        return None, None

    def scenario_info(self, name):
        path, doc = self.scenario_for(name)
        if doc is None:
            return {"name": name, "file": "not found (looked for " + name + ".json in the results and configs folders)",
                    "description": "", "seed": "unknown", "settings": ""}
        sensor = doc.get("sensor")
        seed = f"sensor.seed {sensor.get('seed', 'default')}" if isinstance(sensor, dict) else "no sensor block: exact measurements"
        shown = os.path.relpath(path, ROOT) if os.path.abspath(path).startswith(ROOT + os.sep) else os.path.basename(path)
        # One line per top-level block: short enough to read, every value there.
        settings = "{\n" + ",\n".join(f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in doc.items()) + "\n}"
        return {"name": name, "file": shown, "description": doc.get("description", ""), "seed": seed, "settings": settings}

    # --- simulate -----------------------------------------------------------------------------
    def runs(self):
        found = {}
        for m in sorted(glob.glob(os.path.join(self.results, "*.metrics.json"))):
            name = os.path.basename(m)[: -len(".metrics.json")]
            csv = os.path.join(self.results, name + ".csv")
            try:
                metrics = load_json(m)
                cols = plot_results.read_csv(csv) if os.path.isfile(csv) else None
            except (ValueError, plot_results.PlotError) as e:
                self.problems.append(f"{rel(m, self.results)}: {e}")
                continue
            self.note_version(m, "simulate metrics", metrics.get("ofc_version"))
            n = plot_results.position_count(csv, cols, None) if cols is not None else (3 if "rms_pos" in metrics else 0)
            units = dict(UNITS, chatter=chatter_unit(cols, n), chatter_applied=chatter_unit(cols, n) + ", applied")
            run = {"name": name, "metrics_file": rel(m, self.results), "metrics": metrics, "cols": cols,
                   "scenario": self.scenario_info(name), "figure": None, "n": n,
                   "cells": [(k, units[k], fmt(metrics[k])) for k in METRIC_KEYS if k in metrics]}
            if cols is not None:
                run["figure"] = figure_uri(plot_results.run_figure(name, cols, run["n"]))
            else:
                self.missing.append((f"time histories of {name}", f"{name}.csv is not in the folder: metrics only"))
            found[name] = run
        if not found:
            self.missing.append(("runs (ofc simulate)", "no <name>.metrics.json in the folder"))
        cases, single = [], dict(found)
        for case, (of, baseline) in readme_numbers.CASES.items():
            if of in found and baseline in found:
                a, b = single.pop(of), single.pop(baseline)
                comp = None
                if a["cols"] is not None and b["cols"] is not None:
                    comp = figure_uri(plot_results.comparison_figure([(of, a["cols"], a["n"]), (baseline, b["cols"], b["n"])]))
                cases.append({"case": case, "runs": [a, b], "comparison": comp,
                              "chatter_ratio": fmt(b["metrics"]["chatter"] / a["metrics"]["chatter"])})
            elif of in found or baseline in found:
                self.missing.append((f"{case} case study pair", f"needs both {of} and {baseline}"))
        for r in found.values():
            r.pop("cols")
        return cases, list(single.values())

    # --- sensor comparison -----------------------------------------------------------------------
    def comparison(self):
        folder = os.path.join(self.results, "comparison")
        pat = re.compile(r"^(.+)__(" + "|".join(readme_numbers.SENSOR_KINDS) + r")__seed(\d+)\.metrics\.json$")
        by, files = {}, {}
        for m in glob.glob(os.path.join(folder, "*.metrics.json")):
            g = pat.match(os.path.basename(m))
            if g:
                by.setdefault((g[1], g[2]), []).append((int(g[3]), m))
        tables = []
        for case, (of, baseline) in readme_numbers.CASES.items():
            if not any(k[0] in (of, baseline) for k in by):
                continue
            metrics = {}
            for key, lst in by.items():
                if key[0] in (of, baseline):
                    lst.sort()
                    metrics[key] = [load_json(m) for _, m in lst]
                    files[key] = [rel(m, self.results) for _, m in lst]
                    for _, m in lst:
                        self.note_version(m, "sensor comparison run", metrics[key][-1].get("ofc_version"))
            if (of, readme_numbers.SENSOR_KINDS[0]) not in metrics:
                self.missing.append((f"{case} sensor comparison", f"no {of}__quantised_noisy__seed*.metrics.json"))
                continue
            s = readme_numbers.comparison_summary(metrics, case)
            seeds = sorted({seed for (n, k), lst in by.items() if n in (of, baseline) for seed, _ in lst})
            rows = [{"controller": readme_numbers.LABEL[r["name"]], "scenario": r["name"], "sensor": readme_numbers.LABEL[r["kind"]],
                     "kind": r["kind"], "runs": r["runs"], "files": files[(r["name"], r["kind"])],
                     "cells": [(k, fmt(r["mean"][k])) for k in s["keys"]],
                     "chatter_range": f"{fmt(r['chatter_min'])} - {fmt(r['chatter_max'])}", "status": ", ".join(r["statuses"])}
                    for r in s["rows"]]
            ratios = [{"sensor": readme_numbers.LABEL[kind], "kind": kind, "cells": [(k, fmt(v)) for k, v in r.items()]}
                      for kind, r in s["ratios"]]
            per_seed = f"{fmt(min(s['per_seed']))} to {fmt(max(s['per_seed']))}" if s["per_seed"] else ""
            tables.append({"case": case, "metric_keys": s["keys"], "rows": rows, "ratios": ratios, "per_seed": per_seed,
                           "seeds": ", ".join(map(str, seeds)), "scenarios": [self.scenario_info(of), self.scenario_info(baseline)]})
        if not tables:
            self.missing.append(("sensor comparison tables", "no comparison/<name>__<sensor>__seed<k>.metrics.json "
                                 "(scripts/readme_numbers.py comparison --out RESULTS_DIR/comparison)"))
        return tables

    # --- check -----------------------------------------------------------------------------------
    def checks(self):
        out = []
        for p in sorted(glob.glob(os.path.join(self.results, "*.check.json"))):
            try:
                c = load_json(p)
            except ValueError as e:
                self.problems.append(f"{rel(p, self.results)}: {e}")
                continue
            self.note_version(p, "check report", c.get("ofc_version"))
            f = rel(p, self.results)
            conds = [{"name": f"({k})", "key": k, "lhs": fmt(c[k]["lhs"]), "rhs": fmt(c[k]["rhs"]), "margin": fmt(c[k]["margin"]),
                      "holds": fmt(c[k]["holds"])} for k in ("B11", "B12", "B13", "B14") if k in c]
            lin = c.get("linearisation", {})
            smp = lin.get("sampled", {})
            facts = [("rho (checked)", "rho", fmt(c.get("rho"))),
                     ("rho_max", "rho_max", fmt(c.get("rho_max")) if c.get("rho_max") is not None else "none: (B11)-(B14) hold for no rho"),
                     ("binding condition", "binding", c.get("binding", "-")),
                     ("Omega_rho radius", "omega_radius", fmt(c.get("omega_radius"))),
                     ("||zeta(0)||", "initial_norm", fmt(c.get("initial_norm"))),
                     ("zeta(0) inside Omega_rho", "initial_inside", fmt(c.get("initial_inside"))),
                     ("linearised rate max Re(eig) [1/s]", "linearisation.max_real_part", fmt(lin.get("max_real_part")))]
            if smp:
                facts += [("sampling period T [s]", "linearisation.sampled.period", fmt(smp.get("period"))),
                          ("sampled spectral radius", "linearisation.sampled.spectral_radius", fmt(smp.get("spectral_radius")))]
            if "error" in lin:
                facts.append(("linearisation", "linearisation.error", lin["error"]))
            name = c.get("scenario", os.path.basename(p)[: -len(".check.json")])
            out.append({"name": name, "file": f, "conditions": conds, "facts": facts, "scenario": self.scenario_info(name)})
        if not out:
            self.missing.append(("stability check (ofc check)", "no <name>.check.json"))
        return out

    # --- sweep -----------------------------------------------------------------------------------
    def sweeps(self):
        out = []
        candidates = sorted(glob.glob(os.path.join(self.results, "*.csv")) + glob.glob(os.path.join(self.results, "sweeps", "*.csv")))
        for p in candidates:
            if p.endswith(".summary.csv"):
                continue
            with open(p) as f:
                first = f.readline()
            if not re.match(r"^# ofc \S+ sweep ", first):
                continue
            try:
                rows = plot_sweep.read_sweep(p)
            except plot_sweep.PlotError as e:
                self.problems.append(f"{rel(p, self.results)}: {e}")
                continue
            tokens = first.split()
            version = tokens[2] + (f" (git {tokens[tokens.index('git') + 1]})" if "git" in tokens else "")
            self.note_version(p, "sweep CSV", version)
            paths = [c for c in plot_sweep.varied_paths(rows) if len({r[c] for r in rows}) > 1 and c != "sensor.seed"]
            figs = []
            try:
                if len(paths) >= 2:
                    for m in ("chatter", "rms_att"):
                        figs.append((f"mean {m} over the seeds of each ({paths[0]}, {paths[1]}) cell",
                                     figure_uri(plot_sweep.figure(rows, p, heatmap=(paths[0], paths[1]), metric=m))))
                elif len(paths) == 1:  # with two or more, a spread over seeds would pool the other paths
                    x = paths[0]
                    figs.append((f"rms_att against {x}: every seed, the median and the min-max band",
                                 figure_uri(plot_sweep.figure(rows, p, vs=x, metric="rms_att"))))
            except plot_sweep.PlotError as e:
                self.problems.append(f"{rel(p, self.results)}: {e}")
            failed = sum(1 for r in rows if r.get("status", "ok") != "ok")
            seeds = sorted({r.get("sensor.seed", "") for r in rows} - {""}, key=plot_sweep.number)
            out.append({"file": rel(p, self.results), "runs": len(rows), "failed": failed, "paths": paths,
                        "seeds": ", ".join(seeds) or "the base scenario's", "header": first.strip(), "figures": figs})
        if not out:
            self.missing.append(("sweeps (ofc sweep)", "no sweep CSV (first line `# ofc VERSION sweep ...`) in the folder or sweeps/"))
        return out

    # --- tune ------------------------------------------------------------------------------------
    def tunes(self):
        out = []
        for p in sorted(glob.glob(os.path.join(self.results, "*.evaluations.csv")) +
                        glob.glob(os.path.join(self.results, "tune", "*.evaluations.csv"))):
            with open(p) as f:
                first = f.readline()
            rows = plot_tune.read_evaluations(p)
            if not rows:
                self.problems.append(f"{rel(p, self.results)}: no evaluations")
                continue
            version = first[len("# ofc "):].split(" tune ")[0] if first.startswith("# ofc ") else None
            self.note_version(p, "tune evaluations", version)
            name = os.path.basename(p)[: -len(".evaluations.csv")]
            tuned = os.path.join(os.path.dirname(p), name + "_tuned.json")
            front = os.path.join(os.path.dirname(p), name + ".front.csv")  # `ofc tune --pareto` beside its evaluations
            desc = load_json(tuned).get("description", "") if os.path.isfile(tuned) else "no tuned scenario (no feasible point)"
            figs = [("J of every evaluation and the best feasible J so far", figure_uri(plot_tune.convergence_figure(rows)))]
            if os.path.isfile(front):
                figs.append(("the error-vs-chatter front (ofc tune --pareto) on the held-out seeds, the base gains marked",
                             figure_uri(plot_tune.front_figure(plot_tune.read_evaluations(front)))))
                if not os.path.isfile(tuned):
                    desc = f"{len({r.get('point') for r in rows})} tunings over chatter weights; front in {rel(front, self.results)}"
            err = next((m for m in ("rms_pos", "rms_att") if m in rows[0] and any(r[m] for r in rows)), None)
            if err and "chatter" in rows[0]:
                figs.append((f"{err} against chatter: every evaluation (search seeds), the non-dominated ones joined",
                             figure_uri(plot_tune.evaluations_figure(rows, error=err))))
            feas = [r for r in rows if r["feasible"] == "1"]
            best = min(feas, key=lambda r: float(r["J"])) if feas else None
            out.append({"name": name, "file": rel(p, self.results), "evaluations": len(rows), "feasible": len(feas),
                        "best": fmt(float(best["J"])) if best else "none", "tuned": desc, "figures": figs})
        if not out:
            self.missing.append(("tuning (ofc tune)", "no <name>.evaluations.csv"))
        return out

    # --- region and margins (scripts/plot_region.py, scripts/plot_margins.py) ---------------------
    def module(self, name):
        path = os.path.join(HERE, name + ".py")
        if not os.path.isfile(path):
            return None
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod if hasattr(mod, "make_figures") else None

    def extra(self, kind, table):
        files = sorted(glob.glob(os.path.join(self.results, f"*_{kind}.json")) +
                       glob.glob(os.path.join(self.results, "region", f"*_{kind}.json")) +  # scripts/region_study.sh's folder
                       (glob.glob(os.path.join(self.results, "loop", f"*_{kind}.json")) if kind == "loop" else []) +  # scripts/loop_margins.sh's
                       (glob.glob(os.path.join(self.results, "certificate", f"*_{kind}.json")) if kind == "certify" else []))  # certificate_study.sh's
        if not files:
            self.missing.append((f"{kind} (ofc {kind})", f"no <name>_{kind}.json"))
            return []
        mod = self.module("plot_" + kind)
        out = []
        for p in files:
            try:
                doc = load_json(p)
            except ValueError as e:
                self.problems.append(f"{rel(p, self.results)}: {e}")
                continue
            self.note_version(p, kind, doc.get("ofc_version"))
            figs = []
            if mod is None:
                self.missing.append((f"{kind} plots", f"scripts/plot_{kind}.py with make_figures(json_path) is not in this checkout"))
            else:
                try:
                    figs = [(caption, figure_uri(fig)) for caption, fig in mod.make_figures(p)]
                except Exception as e:  # a plot module's failure is reported on the page; the report is still written
                    self.problems.append(f"scripts/plot_{kind}.py on {rel(p, self.results)}: {type(e).__name__}: {e}")
            out.append({"name": os.path.basename(p)[: -len(f"_{kind}.json")], "file": rel(p, self.results),
                        "table": table(doc, p) if getattr(table, "wants_path", False) else table(doc), "figures": figs})
        return out


def region_table(doc):
    keys = ("theorem_radius", "min", "median", "max", "directions")
    return {"head": list(keys), "rows": [[(k, fmt(doc.get(k))) for k in keys]], "note": None}


def margins_table(doc):
    keys = ("stress", "direction", "nominal", "limit", "binding_metric")
    rows = doc.get("table", doc.get("margins", []))
    out = {"head": list(keys), "rows": [[(k, fmt(r.get(k))) for k in keys] for r in rows if isinstance(r, dict)], "note": None}
    limit = doc.get("spectral_radius_period_limit")
    if isinstance(limit, dict):
        out["note"] = ("spectral_radius_period_limit", ", ".join(f"{k} {fmt(v)}" for k, v in limit.items()))
    elif limit is not None:
        out["note"] = ("spectral_radius_period_limit", fmt(limit))
    return out


def loop_table(doc):
    keys = ("channel", "gain_low", "gain_high", "phase_margin", "delay_margin", "disk_alpha")
    rows = []
    for i, ch in enumerate(doc.get("channels", [])):
        low, high = (ch.get("gain_margin") or [None, None])[:2]
        vals = (i + 1, low, high, ch.get("phase_margin"), ch.get("delay_margin"), (ch.get("disk") or {}).get("alpha"))
        rows.append([(k, fmt(v) if v is not None else "none") for k, v in zip(keys, vals)])
    disk = (doc.get("all") or {}).get("disk") or {}
    note = ("all channels", f"disk alpha in [{fmt(disk.get('alpha_lower'))}, {fmt(disk.get('alpha_upper'))}], "
            f"exact delay margin {fmt(doc.get('delay_margin_exact'))} s") if disk else None
    return {"head": list(keys), "rows": rows, "note": note}


def certify_table(doc, path):
    """Per error coordinate: the l1 and ellipsoid bounds and the largest simulated deviation from the
    fixed point at rest (scripts/plot_certify.py reads the run beside the JSON); the note says what
    is certified and what not."""
    keys = ("coordinate", "l1_bound", "ellipsoid_bound", "simulated_at_rest", "simulated / bound")
    plot = Report.module(None, "plot_certify")
    rows = []
    for name, b, e, sim in (plot.rest_deviation(path) if plot else []):
        rows.append([("coordinate", name), ("l1_bound", fmt(b)), ("ellipsoid_bound", fmt(e)),
                     ("simulated_at_rest", fmt(sim) if sim is not None else "no run"),
                     ("simulated / bound", fmt(sim / b) if sim is not None and b > 0 else "-")])
    prob = doc.get("noise_probability")
    certified = (f"spectral radius {fmt(doc.get('spectral_radius'))}; error box q/2 + K sigma, K = {fmt(doc.get('noise_sigmas'))}: "
                 "the quantiser's part always, the noise part per sample and channel with probability "
                 f"{fmt(prob) if prob is not None else '1 (no noise)'}; NOT certified: " + "; ".join(doc.get("outside", [])))
    return {"head": list(keys), "rows": rows, "note": ("certified", certified)}


certify_table.wants_path = True


def ofc_version(binary):
    if binary and os.access(binary, os.X_OK):
        r = subprocess.run([binary, "--version"], capture_output=True, text=True)
        if r.returncode == 0:
            return r.stdout.strip()
    return None


def build(results, configs, binary):
    rep = Report(results, configs)
    cases, runs = rep.runs()
    page = {
        "title": "ofc report: " + os.path.basename(os.path.abspath(results)),
        "results": os.path.basename(os.path.abspath(results)),
        "ofc_now": ofc_version(binary),
        "cases": cases, "runs": runs, "comparison": rep.comparison(), "checks": rep.checks(),
        "sweeps": rep.sweeps(), "tunes": rep.tunes(),
        "regions": rep.extra("region", region_table), "margins": rep.extra("margins", margins_table),
        "loops": rep.extra("loop", loop_table),
        "certificates": rep.extra("certify", certify_table),
    }
    page["missing"], page["problems"] = rep.missing, rep.problems
    page["provenance"] = rep.provenance
    page["versions"] = sorted({p["version"] for p in rep.provenance})
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(HERE), autoescape=True, undefined=jinja2.StrictUndefined,
                             trim_blocks=True, lstrip_blocks=True)
    return env.get_template("report.html.j2").render(**page)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="results folder (command 1 writes results/)")
    ap.add_argument("--out", help="HTML file (default RESULTS_DIR/report.html)")
    ap.add_argument("--configs", default=os.path.join(ROOT, "configs"), help="where scenario files not in RESULTS_DIR are found")
    ap.add_argument("--ofc", default=os.path.join(ROOT, "build", "ofc"), help="ofc binary asked for --version (the report's own line)")
    a = ap.parse_args()
    if not os.path.isdir(a.results):
        print(f"report.py: error: {a.results}: no such folder", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.results, "report.html")
    html = build(a.results, a.configs, a.ofc)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = f"{out}.tmp.{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(html)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
