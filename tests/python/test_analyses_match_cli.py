"""ofc.certify, ofc.loop and ofc.design give what the CLI writes, bit for bit, for every scenario
and design file of configs/ (docs/python.md). The CLI is the oracle: its files are read back here
as text, independently of the module's conversion. Where the CLI refuses an input (exit 2), the
module raises ofc.InputError with the same message; where its verdict is "no" (exit 1), the
module returns a result that says so.

Deliberate breaks: not yet run on these tests (said here until they are)."""
import json

import numpy as np
import pytest

import ofc
from conftest import CONFIGS, DESIGNS, SCENARIOS, assert_columns_match_csv, cli, cli_error, load_json


def dumps(d):
    return json.dumps(d, sort_keys=True)  # float repr: -0.0 and every last bit are told apart


# The nonlinear certificate (the costly part) on the two spacecraft; the linear one on every config.
NONLINEAR = {"spacecraft_output_feedback", "spacecraft_actuated"}


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
def test_certify(cfg, tmp):
    linear = cfg.stem not in NONLINEAR
    p = cli("certify", cfg, "--json", tmp / "c.json", *(["--linear-only"] if linear else []))
    if p.returncode == 2:
        with pytest.raises(ofc.InputError) as e:
            ofc.certify(cfg, linear_only=linear)
        assert str(e.value) == cli_error(p)
        return
    r = ofc.certify(cfg, linear_only=linear)
    if p.returncode == 1:  # no certificate: the CLI's one line says why, and writes no JSON
        assert not (tmp / "c.json").exists()
        assert p.stdout.strip() == f"ofc certify: {r['scenario']}: {r['status']}"
        return
    assert r.pop("status") == "ok"
    assert dumps(r) == dumps(load_json(tmp / "c.json"))


def test_certify_noise_sigmas(tmp):
    cfg = CONFIGS / "spacecraft_output_feedback.json"
    cli("certify", cfg, "--json", tmp / "c.json", "--linear-only", "--noise-sigmas", 2.5)
    r = ofc.certify(cfg, linear_only=True, noise_sigmas=2.5)
    assert r.pop("status") == "ok" and r["noise_sigmas"] == 2.5
    assert dumps(r) == dumps(load_json(tmp / "c.json"))


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
def test_loop(cfg, tmp):
    p = cli("loop", cfg, "--json", tmp / "l.json", "--csv", tmp / "l.csv", "--points", 200)
    if p.returncode == 2:
        with pytest.raises(ofc.InputError) as e:
            ofc.loop(cfg, points=200)
        assert str(e.value) == cli_error(p)
        return
    r = ofc.loop(cfg, points=200)
    if p.returncode == 1 and "ofc: error: the run failed: " in p.stderr:  # a failed run: its status
        assert "the run failed: " + r["status"] == cli_error(p) and "stable" not in r
        return
    assert r.pop("status") == "ok"
    assert r["stable"] == (p.returncode == 0)
    assert_columns_match_csv(r.pop("responses"), tmp / "l.csv")
    assert dumps(r) == dumps(load_json(tmp / "l.json"))


def test_loop_skew_default_grid(tmp):
    cfg = CONFIGS / "spacecraft_actuated.json"
    cli("loop", cfg, "--json", tmp / "l.json", "--csv", tmp / "l.csv", "--skew", -0.5)
    r = ofc.loop(cfg, skew=-0.5)
    assert r.pop("status") == "ok"
    assert_columns_match_csv(r.pop("responses"), tmp / "l.csv")
    assert dumps(r) == dumps(load_json(tmp / "l.json"))


def short_design(cfg, tmp, **changes):
    """The design file with a budget of a few candidates, one search and one verify seed, its
    base named by an absolute path, written to tmp (the test's current directory)."""
    doc = load_json(cfg)
    doc["base"] = str(CONFIGS / doc["base"])
    doc["budget"] = {"evaluations": 3, "seconds": 600}
    doc["seeds"] = {"search": doc["seeds"]["search"][:1], "verify": doc["seeds"]["verify"][:1]}
    doc.update(changes)
    (tmp / cfg.name).write_text(json.dumps(doc))
    return doc


# design_arm (the Comau proxy) left out: 117 s for its 3 candidates and verification, both ways,
# on the loaded machine; the spacecraft and the Panda (a URDF joint-space arm) take 5 s and 28 s.
@pytest.mark.parametrize("cfg", [c for c in DESIGNS if c.stem != "design_arm"], ids=lambda p: p.stem)
def test_design(cfg, tmp, monkeypatch):
    doc = short_design(cfg, tmp)
    monkeypatch.chdir(tmp)  # design.json's robot paths: relative to --out . / the current directory
    p = cli("design", cfg.name, "--out", ".", "-j", 2, "-q")
    r = ofc.design(cfg.name, jobs=2)
    assert r["pass"] == (p.returncode == 0) and r["infeasible"] == []
    assert_columns_match_csv(r["search"], tmp / "search.csv")
    assert_columns_match_csv(r["verify"], tmp / "verify.csv")
    assert_columns_match_csv(r["requirements"], tmp / "requirements.csv")
    assert dumps(r["scenario"]) == dumps(load_json(tmp / "design.json"))
    for name in ("loop", "certificate"):  # the verification's files of the designed scenario
        assert (r[name] is None) == (not (tmp / f"{name}.json").exists()), r[f"{name}_error"]
        if r[name] is not None:
            assert dumps(r[name]) == dumps(load_json(tmp / f"{name}.json"))  # the files' own JSON: no status key
    if r["export"] is not None:
        assert r["export"]["source"] == (tmp / "export" / r["export"]["source_name"]).read_text()
    assert len(r["search"]["candidate"]) <= 3 and r["best"] in r["search"]["candidate"].tolist()
    names = list(doc["parameters"])
    row = r["search"]["candidate"].tolist().index(r["best"])
    assert [r["parameters"][n] for n in names] == [r["search"][n][row] for n in names]


def test_design_infeasible(tmp, monkeypatch):
    """A torque limit far below what the motion itself needs: refused before any search, as the
    CLI refuses it (exit 1, requirements.csv naming it INFEASIBLE, no search.csv)."""
    cfg = CONFIGS / "design_spacecraft.json"
    doc = load_json(cfg)
    reqs = [dict(q, limit=1e-4) if q["kind"] == "torque_limit" else q for q in doc["requirements"]]
    short_design(cfg, tmp, requirements=reqs)
    monkeypatch.chdir(tmp)
    p = cli("design", cfg.name, "--out", ".", "-q")
    assert p.returncode == 1 and not (tmp / "search.csv").exists()
    r = ofc.design(cfg.name)
    assert not r["pass"] and r["search"] is None and r["scenario"] is None
    assert [i["requirement"] for i in r["infeasible"]] == [f"requirements[{[q['kind'] for q in reqs].index('torque_limit')}]"]
    assert "INFEASIBLE" in r["requirements"]["verdict"].tolist()
    assert_columns_match_csv(r["requirements"], tmp / "requirements.csv")


def test_design_dict_as_its_file(tmp, monkeypatch):
    cfg = CONFIGS / "design_spacecraft.json"
    doc = short_design(cfg, tmp)
    monkeypatch.chdir(tmp)
    a = ofc.design(cfg.name, jobs=1)
    b = ofc.design(doc, jobs=2)  # its base is absolute: no base_dir needed; 2 threads, the same numbers
    for k in ("search", "verify"):
        assert list(a[k]) == list(b[k])
        for n in a[k]:
            x, y = a[k][n], b[k][n]
            assert (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else x.tolist() == y.tolist()), (k, n)
