#!/usr/bin/env python3
"""The GIL released by the module's runs (docs/python.md, "Threads"): N runs of one scenario
(sensor seeds 1..N) made by 1 and by 2 Python threads, wall and CPU time of each, and the
speed-up. The runs of both are compared: the same metrics whatever the thread count.

    PYTHONPATH=build/python /usr/bin/python3 scripts/python_threads.py [--runs N] [--config FILE]

On a loaded machine wall times vary; the CPU time per run says whether the runs themselves got
slower. Prints one markdown table.
"""
import argparse
import json
import os
import time
from concurrent.futures import ThreadPoolExecutor

import ofc

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--config", default=os.path.join(ROOT, "configs", "spacecraft_output_feedback.json"))
    ap.add_argument("--repeat", type=int, default=3, help="timings per thread count; the best is kept")
    a = ap.parse_args()
    with open(a.config) as f:
        base = json.load(f)
    docs = []
    for seed in range(1, a.runs + 1):
        d = json.loads(json.dumps(base))
        d.setdefault("sensor", {})["seed"] = seed
        docs.append(d)
    folder = os.path.dirname(os.path.abspath(a.config))
    run = lambda d: ofc.simulate(d, base_dir=folder)["metrics"]
    results, rows = {}, []
    for threads in (1, 2):
        best = None
        for _ in range(a.repeat):
            w0, c0 = time.perf_counter(), time.process_time()
            with ThreadPoolExecutor(threads) as pool:
                metrics = list(pool.map(run, docs))
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
            if best is None or wall < best[0]:
                best = (wall, cpu)
        results[threads] = metrics
        rows.append((threads, *best))
    assert results[1] == results[2], "the runs differ with the thread count"
    print(f"{a.runs} runs of {os.path.basename(a.config)}, best of {a.repeat}, ofc {ofc.__version__}, {os.cpu_count()} cores\n")
    print("| threads | wall [s] | CPU [s] | runs per wall second | speed-up |")
    print("|---|---|---|---|---|")
    for threads, wall, cpu in rows:
        print(f"| {threads} | {wall:.3f} | {cpu:.3f} | {a.runs / wall:.1f} | {rows[0][1] / wall:.2f} |")


if __name__ == "__main__":
    main()
