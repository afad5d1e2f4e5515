#!/usr/bin/env python3
"""Compare two output trees of scripts/compare_outputs.sh number by number.

    python3 scripts/compare_numbers.py OLD_DIR NEW_DIR [--rel 1e-12] [--metrics-rel 1e-9] FILE...

For a change that may move the last bits (a different but exact evaluation order): each FILE
(relative to both trees) is read as text, split into tokens, and every pair of tokens must be
equal, or both numbers within the relative tolerance: |a - b| <= rel * max(|a|, |b|). Metrics
files (*.metrics.json, *.check.json, *.margins.json, *.region.json) use --metrics-rel, every other
file (logged CSV columns, text) --rel. In a CSV file "relative" is to the column's scale, the
largest |value| of that column in OLD (a logged error that passes through zero has round-off of the
size of its scale, not of its value); elsewhere to max(|a|, |b|). Prints per file the largest
relative difference and where it occurs; exit 0 when every file is within its tolerance, 1 otherwise.
"""
import csv
import re
import sys

NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf|-inf")
TOKEN = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[A-Za-z_]+|\S")


def as_number(tok):
    if NUMBER.fullmatch(tok):
        try:
            return float(tok)
        except ValueError:
            return None
    return None


def compare_csv(old_path, new_path, rel):
    a = [r for r in csv.reader(open(old_path)) if r and not r[0].startswith("#")]
    b = [r for r in csv.reader(open(new_path)) if r and not r[0].startswith("#")]
    if len(a) != len(b) or any(len(r) != len(s) for r, s in zip(a, b)):
        return False, float("inf"), "row or column counts differ"
    head = a[0] + [str(i) for i in range(len(a[0]), max(len(r) for r in a))]
    scale = [0.0] * len(head)
    for r in a[1:]:
        for i, x in enumerate(r):
            v = as_number(x)
            if v is not None:
                scale[i] = max(scale[i], abs(v))
    worst, where = 0.0, ""
    for k, (r, s) in enumerate(zip(a[1:], b[1:])):
        for i, (x, y) in enumerate(zip(r, s)):
            if x == y:
                continue
            fx, fy = as_number(x), as_number(y)
            if fx is None or fy is None:
                return False, float("inf"), "row %d column %s: %r vs %r" % (k + 1, head[i], x, y)
            d = abs(fx - fy) / scale[i] if scale[i] > 0 else abs(fx - fy)
            if d > worst:
                worst, where = d, "row %d column %s: %s vs %s (column scale %.3g)" % (k + 1, head[i], x, y, scale[i])
    return worst <= rel, worst, where


def compare(old_path, new_path, rel):
    if old_path.endswith(".csv"):
        return compare_csv(old_path, new_path, rel)
    a = TOKEN.findall(open(old_path, errors="replace").read())
    b = TOKEN.findall(open(new_path, errors="replace").read())
    if len(a) != len(b):
        return False, float("inf"), "token counts differ (%d vs %d)" % (len(a), len(b))
    worst, where = 0.0, ""
    for i, (x, y) in enumerate(zip(a, b)):
        if x == y:
            continue
        fx, fy = as_number(x), as_number(y)
        if fx is None or fy is None:
            return False, float("inf"), "token %d: %r vs %r" % (i, x, y)
        scale = max(abs(fx), abs(fy))
        r = abs(fx - fy) / scale if scale > 0 else 0.0
        if r > worst:
            worst, where = r, "token %d: %s vs %s" % (i, x, y)
    return worst <= rel, worst, where


def main(argv):
    args = argv[1:]
    rel, metrics_rel = 1e-12, 1e-9
    files = []
    i = 2
    old, new = args[0], args[1]
    while i < len(args):
        if args[i] == "--rel":
            rel = float(args[i + 1]); i += 2
        elif args[i] == "--metrics-rel":
            metrics_rel = float(args[i + 1]); i += 2
        else:
            files.append(args[i]); i += 1
    ok = True
    for f in files:
        is_metric = f.endswith((".metrics.json", ".check.json", ".margins.json", ".region.json"))
        tol = metrics_rel if is_metric else rel
        good, worst, where = compare(old + "/" + f, new + "/" + f, tol)
        ok &= good
        print("%s %s: largest relative difference %.3g (tolerance %.0e) %s" % ("within" if good else "OUTSIDE", f, worst, tol, where))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
