#!/usr/bin/env python3
"""Kill-safety stress: SIGKILL `ofc simulate`, `ofc sweep`, `ofc tune`, `ofc certify` and `ofc design`
at random moments and check that no file under a result's final name is ever partial.

    /usr/bin/python3 scripts/kill_stress.py --ofc build/ofc [--kills 120] [--seed 1] [--work DIR]

For each command a reference run gives the complete outputs and the wall time d. Each trial
first puts, with probability 1/2, a PREVIOUS complete output (of another scenario) under the
final names, starts the command and sends SIGKILL at a moment chosen by the trial's mode, the
modes taking turns for each command:
  uniform   after a delay drawn uniformly from [0, 1.2 d] (seeded: the same --seed draws the
            same delays); under load this mostly lands before anything is written;
  mid-write once a temporary of one of its outputs (NAME.tmp.PID of this process, or a sweep's
            NAME.partial) exists (a busy poll), after a further delay drawn from [0, 0.5 d] for
            the commands that stream rows into a temporary as they run (simulate, sweep, tune);
            at once for certify and design, which write each file whole at the end, and for
            outputs under 64 kB: before the rename;
  rename    as soon as one final name has been replaced (its inode changed): between the renames
            of two outputs.
A kill that leaves a temporary of the killed process behind is counted as mid-write; every
command that streams rows into an output of 64 kB or more (simulate, sweep, tune) needs at least
one; certify and design write each file whole, in microseconds to milliseconds, so theirs are
caught by chance: counted, not required. Then every final name is checked: absent (only when there was no
previous file), the previous bytes, or the reference bytes, nothing else. After a killed sweep,
`ofc sweep --resume` must end with the reference bytes of the CSV and its summary. The
NAME.tmp.PID files a killed process leaves (it cannot remove them) must not carry a final name
and are left in place: ofc removes those of dead processes when it next writes NAME, so after a
last uninterrupted run of each command none may remain. `design` writes a folder: its outputs are
every file the reference or the previous run leaves in it (a file that only one of them writes
may also be absent after a kill). `design` exits 1 when its verification fails; both 0 and 1 are
complete runs here. Prints the counts; exit 1 on any violation.
"""
import argparse
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def spacecraft(t_final, seed=1):
    return {
        "name": "stress",
        "system": {"type": "rigid_body", "inertia": [1.0, 0.63, 0.85]},
        "controller_model": {"inertia": [1.4, 0.882, 1.19]},
        "trajectory": {"duration": 2.0, "attitude": [{"start": [1, 0, 0, 0], "axis": [1, 1, 1], "angle": 0.5235987755982988}]},
        "initial": {"attitude_error": [[-0.0044, -0.0022, -0.0009]]},
        "controller": {"type": "output_feedback", "Kp": 1600, "Kv": 35, "Lambda_d": 0.01, "Lp": 2400, "Lv": 120, "Lambda_e": 0.01},
        "sampling": {"period": 0.005},
        "sensor": {"noise_power": 1e-12, "bits": 12, "range": [-1, 1], "seed": seed},
        "simulation": {"t_final": t_final, "integrator": "arkode_erk"},
    }


def write(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=2)


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Case:
    """One command: its arguments, its result files, and optionally the resume command."""

    def __init__(self, name, args, outputs, resume=None, folder=None, streams=True):
        self.name, self.args, self.outputs, self.resume, self.folder = name, args, outputs, resume, folder
        self.streams = streams  # writes rows as it runs (a temporary lives long) rather than each file at once
        self.reference, self.previous, self.duration = {}, {}, 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ofc", required=True)
    ap.add_argument("--kills", type=int, default=120)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", help="folder for the files (default: a temporary one, removed)")
    a = ap.parse_args()
    ofc = os.path.abspath(a.ofc)
    work = a.work or tempfile.mkdtemp(prefix="ofc_kill_stress_")
    os.makedirs(work, exist_ok=True)
    rng = random.Random(a.seed)
    W = lambda *p: os.path.join(work, *p)

    write(W("sim.json"), spacecraft(200.0))
    write(W("sim_prev.json"), spacecraft(4.0, seed=2))
    write(W("base.json"), spacecraft(3.0))
    write(W("sweep.json"), {"base": "base.json", "grid": {"controller.Kp": [800, 1600, 3200], "controller.Lv": [60, 120, 240]},
                            "seeds": [1, 2, 3, 4, 5, 6, 7, 8]})
    write(W("sweep_prev.json"), {"base": "base.json", "grid": {"controller.Kp": [1000, 2000]}})
    write(W("tune.json"), {"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 30,
                           "parameters": {"controller.Kv": {"min": 10, "max": 80, "log": True},
                                          "controller.Lv": {"min": 60, "max": 240, "log": True}},
                           "objective": {"weights": {"rms_att": 1, "chatter": 0.0004}}, "seeds": [1, 2], "holdout_seeds": [3]})
    write(W("tune_prev.json"), {"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 3,
                                "parameters": {"controller.Kv": {"min": 10, "max": 80, "log": True}},
                                "objective": {"weights": {"rms_att": 1}}, "seeds": [1], "holdout_seeds": [2]})

    write(W("cert.json"), spacecraft(3.0))
    write(W("cert_prev.json"), dict(spacecraft(3.0), controller={"type": "output_feedback", "Kp": 800, "Kv": 35, "Lambda_d": 0.01,
                                                              "Lp": 2400, "Lv": 120, "Lambda_e": 0.01}))
    design = {"name": "stress_design", "base": "base.json", "parameters": {"controller.Kv": [10, 80], "controller.Lv": [60, 240]},
              "requirements": [{"kind": "tracking", "metric": "rms_att", "max": 5e-3}, {"kind": "chatter", "max": 2.0}],
              "seeds": {"search": [1], "verify": [11, 12]}, "budget": {"evaluations": 8, "seconds": 120}}
    write(W("design_base.json"), spacecraft(20.0))
    design["base"] = "design_base.json"  # 20 s runs: the design's search lasts long enough to be killed in it
    write(W("design.json"), design)
    write(W("design_prev.json"), dict(design, parameters={"controller.Kv": [10, 80]}, budget={"evaluations": 3, "seconds": 60}))

    cases = [
        Case("simulate", ["simulate", W("sim.json"), "-q", "--csv", W("sim.csv"), "--metrics", W("sim.metrics.json")],
             [W("sim.csv"), W("sim.metrics.json")]),
        Case("sweep", ["sweep", W("sweep.json"), "-q", "--jobs", "2", "--csv", W("sw.csv")], [W("sw.csv"), W("sw.summary.csv")],
             resume=["sweep", W("sweep.json"), "-q", "--jobs", "2", "--csv", W("sw.csv"), "--resume"]),
        Case("tune", ["tune", W("tune.json"), "-q", "--jobs", "2", "--out", W("tuned.json"), "--evaluations", W("ev.csv")],
             [W("tuned.json"), W("ev.csv")]),
        Case("certify", ["certify", W("cert.json"), "--json", W("cert.out.json"), "--adversarial", W("adv.csv")],
             [W("cert.out.json"), W("adv.csv")], streams=False),
        Case("design", ["design", W("design.json"), "-q", "--jobs", "2", "--out", W("design_out")], [], folder=W("design_out"), streams=False),
    ]
    previous_args = {
        "simulate": ["simulate", W("sim_prev.json"), "-q", "--csv", W("sim.csv"), "--metrics", W("sim.metrics.json")],
        "sweep": ["sweep", W("sweep_prev.json"), "-q", "--csv", W("sw.csv")],
        "tune": ["tune", W("tune_prev.json"), "-q", "--out", W("tuned.json"), "--evaluations", W("ev.csv")],
        "certify": ["certify", W("cert_prev.json"), "--json", W("cert.out.json"), "--adversarial", W("adv.csv")],
        "design": ["design", W("design_prev.json"), "-q", "--jobs", "2", "--out", W("design_out")],
    }

    def run_complete(args):
        """A run to its end: exit 0, or 1 for a design whose verification fails (a complete verdict)."""
        r = subprocess.run([ofc] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode not in ((0, 1) if args[0] == "design" else (0,)):
            sys.exit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr.strip()[:300]}")

    def folder_files(case):
        """Every file under a folder case's folder (its subfolders too), temporaries left out."""
        if not case.folder or not os.path.isdir(case.folder):
            return []
        return sorted(os.path.join(d, f) for d, _, names in os.walk(case.folder) for f in names if ".tmp." not in f)

    def clean(case):
        for f in case.outputs + folder_files(case) + ([case.outputs[0] + ".partial"] if case.outputs else []):
            if os.path.exists(f):
                os.remove(f)

    for case in cases:  # the previous outputs, then the reference ones with their duration
        clean(case)
        run_complete(previous_args[case.name])
        previous_files = folder_files(case)
        case.previous = {f: read(f) for f in case.outputs + previous_files}
        clean(case)
        t0 = time.monotonic()
        run_complete(case.args)
        case.duration = time.monotonic() - t0
        if case.folder:  # every file either run leaves in the folder is an output
            case.outputs = sorted(set(folder_files(case)) | set(previous_files))
        case.reference = {f: read(f) for f in case.outputs if os.path.exists(f)}
        same = [f for f in case.outputs if case.reference.get(f) is not None and case.reference.get(f) == case.previous.get(f)]
        # A folder may hold files that do not depend on the inputs (e.g. the exported C's fixed
        # part); for those "previous" and "complete" are the same bytes, and both are legal.
        if (same and not case.folder) or len(same) == len(case.outputs):
            sys.exit(f"{case.name}: the previous and the new outputs must differ")

    counts = {c.name: {"kills": 0, "finished_first": 0, "mid_write": 0, "files_checked": 0, "absent": 0, "previous": 0,
                       "complete": 0, "resumes": 0, "resumes_matched": 0, "stale_tmp": 0} for c in cases}
    modes = ("uniform", "mid-write", "rename")
    trials_of = {c.name: 0 for c in cases}
    violations = []

    def small(case):
        return max(len(b) for b in case.reference.values()) < 65536

    def temporaries(case, pid):
        """The temporaries process `pid` writes for `case`: NAME.tmp.PID, and a sweep's NAME.partial."""
        found = [f + ".tmp." + str(pid) for f in case.outputs if os.path.exists(f + ".tmp." + str(pid))]
        if case.resume and os.path.exists(case.outputs[0] + ".partial"):
            found.append(case.outputs[0] + ".partial")
        return found

    def inode(f):
        try:
            return os.stat(f).st_ino
        except FileNotFoundError:
            return None

    for trial in range(a.kills):
        case = cases[trial % len(cases)]
        c = counts[case.name]
        mode = modes[trials_of[case.name] % len(modes)]
        trials_of[case.name] += 1
        clean(case)
        with_previous = rng.random() < 0.5
        if with_previous:
            if case.folder:
                os.makedirs(case.folder, exist_ok=True)
            for f, b in case.previous.items():
                os.makedirs(os.path.dirname(f), exist_ok=True)
                with open(f, "wb") as out:
                    out.write(b)
        delay = rng.uniform(0.0, 1.2 * case.duration)
        extra = rng.uniform(0.0, 0.5 * case.duration)
        if small(case) or not case.streams:
            extra = 0.0  # a file written at once, not streamed: kill as soon as its temporary is seen
        before = {f: inode(f) for f in case.outputs}
        p = subprocess.Popen([ofc] + case.args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t0 = time.monotonic()
        if mode == "uniform":
            time.sleep(delay)
        else:  # poll (0.5 ms) for the moment the mode waits for, or the end of the process
            while p.poll() is None and time.monotonic() - t0 < 60:
                if mode == "mid-write" and temporaries(case, p.pid):
                    time.sleep(extra)
                    break
                if mode == "rename" and any(inode(f) != before[f] for f in case.outputs):
                    break
                if mode != "mid-write":  # mid-write: a busy poll, so that the short writes of small outputs are seen
                    time.sleep(0.0005)
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            c["kills"] += 1
            p.wait()
            if temporaries(case, p.pid):
                c["mid_write"] += 1
        else:
            c["finished_first"] += 1
        p.wait()
        for f in case.outputs:
            c["files_checked"] += 1
            if not os.path.exists(f):
                # absent is fine when nothing was there before: no previous file, or none of this name
                state = "absent" if not with_previous or f not in case.previous else "VANISHED"
            else:
                b = read(f)
                state = ("complete" if b == case.reference.get(f) else
                         "previous" if with_previous and b == case.previous.get(f) else "PARTIAL")
            if state in ("absent", "previous", "complete"):
                c[state] += 1
            else:
                violations.append(f"trial {trial} ({case.name}, {mode} kill after {time.monotonic() - t0:.3f} s): "
                                  f"{os.path.basename(f)} is {state}")
        c["stale_tmp"] += len(glob.glob(W("*.tmp." + str(p.pid))))
        if case.folder:
            c["stale_tmp"] += len(glob.glob(os.path.join(case.folder, "**", "*.tmp." + str(p.pid)), recursive=True))
        if case.resume:
            c["resumes"] += 1
            r = subprocess.run([ofc] + case.resume, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode == 0 and all(os.path.exists(f) and read(f) == case.reference[f] for f in case.outputs) \
                    and not os.path.exists(case.outputs[0] + ".partial"):
                c["resumes_matched"] += 1
            else:
                violations.append(f"trial {trial} ({case.name}, {mode} kill): --resume did not end with the reference bytes"
                                  f" (status {r.returncode}: {r.stderr.strip()[:200]})")

    # The killed processes' temporaries stayed in place; one uninterrupted run of each command
    # must remove those of its outputs (their processes are dead).
    stale_left = len(glob.glob(W("*.tmp.*"))) + sum(len(glob.glob(os.path.join(c.folder, "**", "*.tmp.*"), recursive=True)) for c in cases if c.folder)
    for case in cases:
        clean(case)
        run_complete(case.args)
        for f in case.outputs:
            for s in glob.glob(glob.escape(f) + ".tmp.*"):
                violations.append(f"{case.name}: {os.path.basename(s)} of a dead process is still there after an uninterrupted run")
    # Only the commands that stream rows into a long-lived temporary must have been caught
    # mid-write: certify and design write each file whole in microseconds to milliseconds, so a
    # kill lands inside one by chance (counted, not required; 6 of 30 trials at --kills 150).
    for case in cases:
        if counts[case.name]["kills"] and not counts[case.name]["mid_write"] and case.streams and not small(case):
            violations.append(f"{case.name}: no SIGKILL landed while a temporary file was open (mid-write)")

    total_kills = sum(c["kills"] for c in counts.values())
    print(f"kill stress: {a.kills} trials, {total_kills} SIGKILLs (seed {a.seed})")
    for c in cases:
        n = counts[c.name]
        print(f"  {c.name:9s} reference {c.duration:.2f} s: {n['kills']} killed, {n['finished_first']} finished before the signal; "
              f"{n['mid_write']} mid-write; {n['files_checked']} files checked: {n['absent']} absent, {n['previous']} previous, {n['complete']} complete; "
              f"{n['stale_tmp']} stale temporary files" + (f"; resumes {n['resumes_matched']}/{n['resumes']} matched" if c.resume else ""))
    print(f"  {stale_left} temporary files of killed processes were left; the next uninterrupted runs removed those of their outputs")
    for v in violations:
        print("VIOLATION:", v)
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
    sys.exit(1 if violations else 0)


if __name__ == "__main__":
    main()
