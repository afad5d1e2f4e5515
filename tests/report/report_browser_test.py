#!/usr/bin/env python3
"""ctest ReportBrowser: scripts/report.py on a results folder that `ofc` writes here (two short
spacecraft runs, their check, a sensor comparison over two seeds, a 2 x 2 x 2 and a 3 x 2
sweep), opened in headless Chromium through Selenium. Asserts:
  - the page loads with no console message of level SEVERE (an error);
  - every <img> decoded with a non-zero natural size, every <svg> has a non-zero box, and there
    are as many figures as the folder calls for (2 runs + their comparison + 2 heat maps + 1
    seed-spread plot);
  - every number of a metrics or check table, read back from the rendered DOM, equals the value in
    the JSON file it came from to the printed 4 significant digits, and every metric of every
    metrics file is shown;
  - the comparison table's means and ratios equal means over the metrics files computed here;
  - the parts without files (tune, region, margins) are listed as missing;
  - then, with a short tune, region, margins, loop and certify run added to the folder (and a run at
    rest beside the certificate), a second report: those five parts are rendered (not missing),
    their figures decode, their table cells and the tune summary equal the files to 4 digits (the
    loop's per channel; the certificate's bounds per coordinate, and the simulated deviation at rest
    computed here from the run's CSV); and two builds of that report are the same bytes.
A number "to 4 significant digits" must be printed with at most 4 of them (a fifth digit, even a
right one, is a failure: the page promises 4).
Exit 77 (ctest SKIP_RETURN_CODE) with a message only when no browser can start.
Deliberate breaks of scripts/report.py seen failing (2026-12-24, a copy run with --source): the loop
table's gain_low and gain_high swapped (6 failures), the certificate's "simulated / bound" written
as bound / simulated (6 failures).

    /usr/bin/python3 tests/report/report_browser_test.py --ofc BUILD/ofc --source SOURCE_DIR
"""
import argparse
import copy
import glob
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

SCHEMES = ("spacecraft_output_feedback", "spacecraft_passivity_filter")
failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print("FAIL:", message)


def significant_digits(shown):
    """How many significant digits the text of a number carries ("0.001234" 4, "1.5e-05" 2, "120" 3)."""
    mantissa = shown.strip().lstrip("+-").lower().split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) if "." not in shown.split("e")[0] else len(mantissa)


def same_to_4_digits(shown, value):
    """`shown` is `value` printed with 4 significant digits: no more than 4 of them, and at most
    half a unit of the 4th digit off."""
    try:
        s = float(shown)
    except ValueError:
        return False
    if significant_digits(shown) > 4:
        return False
    if value == 0:
        return s == 0
    half_unit = 0.5 * 10 ** (math.floor(math.log10(abs(value))) - 3)
    return abs(s - value) <= half_unit * (1 + 1e-9)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):  # 1: check's negative answer or a failed run, still a result
        sys.exit(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr}")
    return r


def make_results(ofc, source, results):
    os.makedirs(os.path.join(results, "comparison"))
    os.makedirs(os.path.join(results, "sweeps"))
    docs = {}
    for name in SCHEMES:
        with open(os.path.join(source, "configs", name + ".json")) as f:
            doc = json.load(f)
        doc["simulation"]["t_final"] = 0.5  # short: the report, not the controller, is under test
        docs[name] = doc
        path = os.path.join(results, name + ".json")
        with open(path, "w") as f:
            json.dump(doc, f, indent=2)
        run([ofc, "simulate", path, "-q", "--csv", os.path.join(results, name + ".csv"),
             "--metrics", os.path.join(results, name + ".metrics.json")])
    run([ofc, "check", os.path.join(results, SCHEMES[0] + ".json"), "--json", os.path.join(results, SCHEMES[0] + ".check.json")])
    # The comparison's file naming (scripts/readme_numbers.py): <name>__<sensor>__seed<k>.
    for name, doc in docs.items():
        for kind, seeds in (("quantised_noisy", (1, 2)), ("noise_only", (1, 2)), ("exact", (1,))):
            for seed in seeds:
                v = copy.deepcopy(doc)
                if kind == "exact":
                    v.pop("sensor")
                else:
                    if kind == "noise_only":
                        v["sensor"] = {k: x for k, x in v["sensor"].items() if k not in ("bits", "range")}
                    v["sensor"]["seed"] = seed
                stem = os.path.join(results, "comparison", f"{name}__{kind}__seed{seed}")
                v["name"] = os.path.basename(stem)
                with open(stem + ".json", "w") as f:
                    json.dump(v, f)
                run([ofc, "simulate", stem + ".json", "-q", "--csv", stem + ".csv", "--metrics", stem + ".metrics.json"])
    base = copy.deepcopy(docs[SCHEMES[0]])
    base["simulation"]["t_final"] = 0.3
    with open(os.path.join(results, "sweeps", "base.json"), "w") as f:
        json.dump(base, f)
    sweep = {"base": "base.json", "grid": {"controller.Kp": [800, 1600], "controller.Lv.attitude": [60, 120]}, "seeds": [1, 2]}
    with open(os.path.join(results, "sweeps", "tiny_sweep.json"), "w") as f:
        json.dump(sweep, f)
    run([ofc, "sweep", os.path.join(results, "sweeps", "tiny_sweep.json"), "-q", "--jobs", "2",
         "--csv", os.path.join(results, "sweeps", "tiny_sweep.csv")])
    sweep = {"base": "base.json", "grid": {"controller.Kp": [800, 1600, 3200]}, "seeds": [1, 2]}
    with open(os.path.join(results, "sweeps", "tiny_line.json"), "w") as f:
        json.dump(sweep, f)
    run([ofc, "sweep", os.path.join(results, "sweeps", "tiny_line.json"), "-q", "--jobs", "2",
         "--csv", os.path.join(results, "sweeps", "tiny_line.csv")])


def add_tune_region_margins(ofc, results):
    """A 4-evaluation tune, a 2-direction region, a margins table, the loop margins and the linear
    certificate (with a run at rest beside it) of the short spacecraft."""
    with open(os.path.join(results, "sweeps", "base.json")) as f:
        base = json.load(f)
    base["name"] = "tiny"
    with open(os.path.join(results, "tiny.json"), "w") as f:
        json.dump(base, f)
    tune = {"name": "tiny_tune", "base": "tiny.json", "algorithm": "LN_COBYLA", "max_evals": 4,
            "parameters": {"controller.Kv": {"min": 20, "max": 60, "log": True}},
            "objective": {"weights": {"rms_att": 1, "chatter": 1e-4}}, "seeds": [1], "holdout_seeds": [2]}
    with open(os.path.join(results, "tiny_tune.json"), "w") as f:
        json.dump(tune, f)
    run([ofc, "tune", os.path.join(results, "tiny_tune.json"), "-q", "--jobs", "2", "--out", os.path.join(results, "tiny_tune_tuned.json"),
         "--evaluations", os.path.join(results, "tiny_tune.evaluations.csv")])
    stem = os.path.join(results, "tiny")
    run([ofc, "region", stem + ".json", "-q", "--directions", "2", "--resolution", "0.5", "--slice-directions", "4", "--jobs", "2",
         "--csv", stem + "_region.csv", "--json", stem + "_region.json", "--slice-csv", stem + "_region_slice.csv"])
    run([ofc, "margins", stem + ".json", "--seeds", "1", "--resolution", "0.5", "--max-factor", "2", "--jobs", "2",
         "--csv", stem + "_margins.csv", "--json", stem + "_margins.json"])
    run([ofc, "loop", stem + ".json", "--points", "200", "--json", stem + "_loop.json", "--csv", stem + "_loop.csv"])
    run([ofc, "certify", stem + ".json", "--linear-only", "--json", stem + "_certify.json"])
    # The run at rest that the certificate's table and figure set beside the bounds: the same
    # scenario with its real sensor, 0.3 s past the end of the motion.
    base["simulation"]["t_final"] = base["trajectory"]["duration"] + 0.3
    with open(stem + "_rest.json", "w") as f:
        json.dump(base, f)
    run([ofc, "simulate", stem + "_rest.json", "-q", "--csv", stem + "_certify_rest.csv"])


def render(source, results, page, ofc):
    r = subprocess.run([sys.executable, os.path.join(source, "scripts", "report.py"), results, "--out", page, "--ofc", ofc],
                       capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.strip() == page, f"report.py: exit {r.returncode}, stdout {r.stdout!r}, stderr {r.stderr}")
    return r.returncode == 0


def figures_decode(driver, what):
    """Every <img> of the loaded page decodes in full; returns (images, svgs)."""
    # decode() rejects for an image that does not decode in full (naturalWidth alone comes
    # from the PNG header and is non-zero even for a truncated file).
    driver.set_script_timeout(30)
    imgs = driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "Promise.allSettled(Array.from(document.images).map(i => i.decode())).then(rs => done("
        "Array.from(document.images).map((i, k) => [i.alt, i.complete && rs[k].status === 'fulfilled' && opaque(i), i.naturalWidth, i.naturalHeight])));"
        # A truncated PNG still decodes, its missing rows transparent: every matplotlib
        # figure has an opaque background, so its last row must be opaque.
        "function opaque(i) { const c = document.createElement('canvas'); c.width = i.naturalWidth; c.height = i.naturalHeight;"
        " const g = c.getContext('2d'); g.drawImage(i, 0, 0); const d = g.getImageData(0, c.height - 1, c.width, 1).data;"
        " for (let k = 3; k < d.length; k += 4) if (d[k] !== 255) return false; return c.width > 0; }")
    svgs = driver.execute_script(
        "return Array.from(document.querySelectorAll('svg')).map(s => { const b = s.getBoundingClientRect(); return [b.width, b.height]; });")
    for alt, complete, w, h in imgs:
        check(complete and w > 0 and h > 0, f"{what}: figure '{alt}' not decoded in full (decode() and an opaque last row): {complete}, {w} x {h}")
    for w, h in svgs:
        check(w > 0 and h > 0, f"{what}: an svg of size {w} x {h}")
    return imgs, svgs


def check_tune_region_margins(driver, results):
    """The second report: the three parts rendered from their files."""
    missing = driver.execute_script("const m = document.getElementById('missing'); return m ? m.textContent : '';")
    for part in ("tuning (ofc tune)", "region (ofc region)", "margins (ofc margins)", "loop (ofc loop)", "certify (ofc certify)"):
        check(part not in missing, f"'{part}' is listed as missing although its files are there: {missing!r}")
    for section in ("tunes", "regions", "margins", "loops", "certificates"):
        n = driver.execute_script(f"const h = document.getElementById('{section}'); if (!h) return -1; let k = 0;"
                                  " for (let e = h.nextElementSibling; e && e.tagName !== 'H2'; e = e.nextElementSibling)"
                                  " k += e.querySelectorAll('img').length; return k;")
        check(n > 0, f"the {section} section is not rendered with figures ({n})")
    # The tune summary: evaluations, feasible ones and the best feasible J, from the CSV.
    with open(os.path.join(results, "tiny_tune.evaluations.csv")) as f:
        rows = [l.rstrip("\n").split(",") for l in f if not l.startswith("#")]
    head, rows = rows[0], rows[1:]
    feas = [r for r in rows if r[head.index("feasible")] == "1"]
    text = driver.execute_script("return document.getElementById('tunes').nextElementSibling.nextElementSibling.textContent;")
    check(f"{len(rows)} evaluations, {len(feas)} feasible" in text, f"tune summary {text!r}: expected {len(rows)} evaluations, {len(feas)} feasible")
    best = min(float(r[head.index("J")]) for r in feas)
    shown = text.split("best feasible J = ")[1].split(" ")[0].rstrip(".") if "best feasible J = " in text else ""
    check(same_to_4_digits(shown, best), f"tune: best feasible J shown {shown!r}, from the CSV {best!r}")
    # The region and margins tables: each cell is the JSON's value, to 4 digits.
    tables = driver.execute_script(
        "return Array.from(document.querySelectorAll('table.extra')).map(t => [t.dataset.file,"
        " Array.from(t.querySelectorAll('th')).map(h => h.textContent.trim()),"
        " Array.from(t.querySelectorAll('tr')).slice(1).map(r => Array.from(r.querySelectorAll('td')).map(c => c.textContent.trim()))]);")
    check(sorted(f for f, _, _ in tables) == ["tiny_certify.json", "tiny_loop.json", "tiny_margins.json", "tiny_region.json"],
          f"extra tables: {[f for f, _, _ in tables]}")
    for f, head, trs in tables:
        if f == "tiny_loop.json":
            check_loop_table(os.path.join(results, f), head, trs)
            continue
        if f == "tiny_certify.json":
            check_certificate_table(os.path.join(results, f), head, trs)
            continue
        with open(os.path.join(results, f)) as fh:
            doc = json.load(fh)
        docs = [doc] if "region" in f else doc["table"]
        check(len(trs) == len(docs), f"{f}: {len(trs)} rows shown, {len(docs)} in the file")
        for tr, d in zip(trs, docs):
            for key, text in zip(head, tr):
                value = d.get(key)
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    check(same_to_4_digits(text, value), f"{f} {key}: shown {text!r}, file {value!r}")
                else:
                    check(text == ("-" if value is None else str(value)), f"{f} {key}: shown {text!r}, file {value!r}")


def shown_as(text, value):
    """A table cell against its file's value: 4 digits for a number, "none" for a null."""
    return text == "none" if value is None else same_to_4_digits(text, value)


def check_loop_table(path, head, trs):
    """Per channel: the gain margins, phase, classical delay and disk margins of the loop's JSON."""
    with open(path) as fh:
        doc = json.load(fh)
    check(head == ["channel", "gain_low", "gain_high", "phase_margin", "delay_margin", "disk_alpha"], f"loop table head {head}")
    check(len(trs) == len(doc["channels"]), f"loop: {len(trs)} rows shown, {len(doc['channels'])} channels in the file")
    for i, (tr, ch) in enumerate(zip(trs, doc["channels"])):
        want = (i + 1, ch["gain_margin"][0], ch["gain_margin"][1], ch["phase_margin"], ch["delay_margin"], ch["disk"]["alpha"])
        for key, text, value in zip(head, tr, want):
            check(shown_as(text, value), f"loop channel {i + 1} {key}: shown {text!r}, file {value!r}")


def check_certificate_table(path, head, trs):
    """Per error coordinate (positions, attitudes, estimate errors, in the file's order): the l1 and
    ellipsoid bounds of the JSON, and the largest deviation from the fixed point's errors over the
    run at rest beside it, computed here from its CSV."""
    with open(path) as fh:
        doc = json.load(fh)
    l1, el, off = doc["ultimate_bound"]["l1"], doc["ultimate_bound"]["ellipsoid"], doc["fixed_point_errors"]
    want = [(b, el["pos"][k], off["pos"][k], f"ed_{k + 1}") for k, b in enumerate(l1.get("pos", []))]
    n = len(want)
    for body, bs in enumerate(l1.get("att", [])):
        want += [(b, el["att"][body][k], off["att"][body][k], f"ed_{n + 3 * body + k + 1}") for k, b in enumerate(bs)]
    want += [(b, el["est"][k], off["est"][k], f"ee_{k + 1}") for k, b in enumerate(l1.get("est", []))]
    with open(path[: -len(".json")] + "_rest.csv") as fh:
        rows = [l.rstrip("\n").split(",") for l in fh if not l.startswith("#")]
    cols, rows = rows[0], [r for r in rows[1:] if float(r[0]) >= doc["rest_time"]]
    check(len(rows) > 0, "certificate: the run at rest has no row after rest_time")
    check(len(trs) == len(want), f"certificate: {len(trs)} rows shown, {len(want)} coordinates in the file")
    for tr, (b, e, e0, col) in zip(trs, want):
        sim = max(abs(float(r[cols.index(col)]) - e0) for r in rows)
        cells = dict(zip(head, tr))
        check(same_to_4_digits(cells["l1_bound"], b), f"certificate {col} l1 bound: shown {cells['l1_bound']!r}, file {b!r}")
        check(same_to_4_digits(cells["ellipsoid_bound"], e), f"certificate {col} ellipsoid: shown {cells['ellipsoid_bound']!r}, file {e!r}")
        check(same_to_4_digits(cells["simulated_at_rest"], sim), f"certificate {col} at rest: shown {cells['simulated_at_rest']!r}, from the csv {sim!r}")
        check(same_to_4_digits(cells["simulated / bound"], sim / b), f"certificate {col} ratio: shown {cells['simulated / bound']!r}, {sim / b!r}")


def start_browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        return None, f"python3-selenium is missing ({e})"
    opts = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,900"):
        opts.add_argument(a)
    for b in ("/usr/bin/chromium", shutil.which("chromium") or "", shutil.which("chromium-browser") or ""):
        if b and os.path.exists(b):
            opts.binary_location = b
            break
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver_path = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    try:
        return webdriver.Chrome(service=Service(driver_path), options=opts), ""
    except Exception as e:  # no browser, no driver, or it cannot start here
        return None, f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"


def dig(doc, dotted):
    for part in dotted.split("."):
        doc = doc[part]
    return doc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ofc", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="ofc_report_test_")
    try:
        results = os.path.join(tmp, "results")
        make_results(a.ofc, a.source, results)
        page = os.path.join(tmp, "report.html")
        if not render(a.source, results, page, a.ofc):
            return 1
        html = open(page, encoding="utf-8").read()
        check("<script" not in html.lower(), "the report holds a script")
        check("http://" not in html and "https://" not in html, "the report names a network address")

        driver, why = start_browser()
        if driver is None:
            print(f"SKIP: no headless browser can start ({why}); install chromium, chromium-driver and python3-selenium "
                  "(scripts/install_deps.sh)")
            return 77
        try:
            driver.set_page_load_timeout(30)
            driver.get("file://" + page)
            state = driver.execute_script("return document.readyState")
            check(state == "complete", f"document.readyState {state}")
            logs = driver.get_log("browser")
            errors = [l for l in logs if l.get("level") == "SEVERE"]
            check(not errors, f"console errors: {errors}")

            imgs, svgs = figures_decode(driver, "first report")
            check(len(imgs) + len(svgs) == 6, f"expected 6 figures (2 runs, 1 comparison, 2 heat maps, 1 seed spread), found {len(imgs)} img + {len(svgs)} svg")
            cells = driver.execute_script(
                "return Array.from(document.querySelectorAll('[data-src]')).map(e => [e.dataset.src, e.textContent.trim()]);")
            shown = set()
            for src, text in cells:
                f, key = src.split("#", 1)
                with open(os.path.join(results, f)) as fh:
                    value = dig(json.load(fh), key)
                shown.add((f, key))
                if isinstance(value, bool):
                    check(text == ("yes" if value else "no"), f"{src}: shown {text!r}, file {value!r}")
                elif isinstance(value, str):
                    check(text == value, f"{src}: shown {text!r}, file {value!r}")
                elif value is None:
                    check(text.startswith("none"), f"{src}: shown {text!r} for null")
                else:
                    check(same_to_4_digits(text, value), f"{src}: shown {text!r}, file {value!r}")
            for m in glob.glob(os.path.join(results, "*.metrics.json")):
                f = os.path.relpath(m, results)
                for key in json.load(open(m)):
                    if key != "ofc_version":
                        check((f, key) in shown, f"{f}#{key} is not in the report")
            check(("spacecraft_output_feedback.check.json", "B12.lhs") in shown, "the check table is not in the report")

            # The comparison: means over the seeds' files, computed here.
            rows = driver.execute_script(
                "return Array.from(document.querySelectorAll('table.comparison tr[data-kind]')).map(r => "
                "[r.dataset.scenario, r.dataset.kind, Array.from(r.querySelectorAll('[data-mean]')).map(c => [c.dataset.mean, c.textContent.trim()])]);")
            check(len(rows) == 6, f"expected 6 comparison rows (2 schemes x 3 sensors), found {len(rows)}")
            means = {}
            for scen, kind, vals in rows:
                files = sorted(glob.glob(os.path.join(results, "comparison", f"{scen}__{kind}__seed*.metrics.json")))
                ms = [json.load(open(p)) for p in files]
                check(len(ms) == (1 if kind == "exact" else 2), f"{scen} {kind}: {len(ms)} files")
                for key, text in vals:
                    mean = statistics.fmean(m[key] for m in ms)
                    means[(scen, kind, key)] = mean
                    check(same_to_4_digits(text, mean), f"comparison {scen} {kind} {key}: shown {text!r}, mean of files {mean!r}")
            ratios = driver.execute_script(
                "return Array.from(document.querySelectorAll('table.ratios tr[data-kind]')).map(r => "
                "[r.dataset.kind, Array.from(r.querySelectorAll('[data-ratio]')).map(c => [c.dataset.ratio, c.textContent.trim()])]);")
            check(len(ratios) == 3, f"expected 3 ratio rows, found {len(ratios)}")
            for kind, vals in ratios:
                check(any(k == "chatter" for k, _ in vals), f"no chatter ratio for {kind}")
                for key, text in vals:
                    want = means[(SCHEMES[1], kind, key)] / means[(SCHEMES[0], kind, key)]
                    check(same_to_4_digits(text, want), f"ratio {kind} {key}: shown {text!r}, from files {want!r}")

            missing = driver.execute_script("return document.getElementById('missing').textContent;")
            for part in ("tuning", "region", "margins"):
                check(part in missing, f"'{part}' is not listed as missing: {missing!r}")
            version = subprocess.run([a.ofc, "--version"], capture_output=True, text=True).stdout.strip()
            body = driver.execute_script("return document.body.textContent;")
            check(version.startswith("ofc ") and version in body and version[len("ofc "):] in body, f"the report does not record {version!r}")

            # The second report: tune, region and margins added.
            add_tune_region_margins(a.ofc, results)
            page2, page3 = os.path.join(tmp, "report2.html"), os.path.join(tmp, "report3.html")
            if render(a.source, results, page2, a.ofc) and render(a.source, results, page3, a.ofc):
                with open(page2, "rb") as f2, open(page3, "rb") as f3:
                    check(f2.read() == f3.read(), "two builds of the same report differ")
                driver.get("file://" + page2)
                errors = [l for l in driver.get_log("browser") if l.get("level") == "SEVERE"]
                check(not errors, f"second report: console errors: {errors}")
                imgs2, _ = figures_decode(driver, "second report")
                check(len(imgs2) > len(imgs), f"second report: {len(imgs2)} figures, no more than the first's {len(imgs)}")
                check_tune_region_margins(driver, results)
        finally:
            driver.quit()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
