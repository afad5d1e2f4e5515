"""Shared helpers of the Python module's tests (docs/python.md). ctest runs each test file with
Debian's /usr/bin/python3 and sets PYTHONPATH (the module's build folder), OFC_BINARY (the CLI
these tests compare the module with) and OFC_SOURCE_DIR (the configs)."""
import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

for _name in ("OFC_BINARY", "OFC_SOURCE_DIR"):
    if _name not in os.environ:
        raise RuntimeError(f"{_name} is not set: run these tests through ctest (docs/python.md)")

OFC = os.environ["OFC_BINARY"]
SOURCE = pathlib.Path(os.environ["OFC_SOURCE_DIR"])
CONFIGS = SOURCE / "configs"
SCENARIOS = sorted(p for p in CONFIGS.glob("*.json") if not p.name.startswith(("sweep_", "tune_", "design_")))
SWEEPS = sorted(CONFIGS.glob("sweep_*.json"))
TUNES = sorted(CONFIGS.glob("tune_*.json"))
DESIGNS = sorted(CONFIGS.glob("design_*.json"))


def cli(*args, cwd=None):
    """`ofc ARGS...`: the completed process (exit status 0, 1 or 2 expected, never a crash)."""
    p = subprocess.run([OFC, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert p.returncode in (0, 1, 2), f"ofc {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p


def cli_error(p):
    """The message of `ofc: error: MESSAGE` on the CLI's stderr (exit 2)."""
    lines = [l for l in p.stderr.splitlines() if l.startswith("ofc: error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("ofc: error: "):]


def csv_fields(path):
    """A CSV file as (column names, {name: [field text, ...]}), '#' lines skipped."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    names = rows[0]
    return names, {n: [r[i] if i < len(r) else "" for r in rows[1:]] for i, n in enumerate(names)}


def same_bits(a, b):
    """Two float64 arrays equal bit for bit, NaN in the same places (of either sign: the CLI
    writes every NaN as `nan`, so its sign bit is not in the file)."""
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    na, nb = np.isnan(a), np.isnan(b)
    return np.array_equal(na, nb) and np.array_equal(a[~na].view(np.uint64), b[~nb].view(np.uint64))


def assert_columns_match_csv(columns, path):
    """The module's columns against the CLI's CSV file: the same names in the same order, and
    every value the same (a number parsed by Python's float(), which rounds correctly as strtod
    does: the CLI writes the shortest text that reads back to the same double; empty = NaN)."""
    names, fields = csv_fields(path)
    assert list(columns) == names
    for n in names:
        a = columns[n]
        if a.dtype.kind == "f":
            assert same_bits(a, [float(x) if x != "" else float("nan") for x in fields[n]]), n
        elif a.dtype.kind == "i":
            assert a.tolist() == [int(x) for x in fields[n]], n
        else:
            assert a.tolist() == fields[n], n


def load_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
