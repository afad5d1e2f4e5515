"""ofc.sweep, ofc.region, ofc.margins and ofc.tune give what the CLI writes, bit for bit, for every
sweep and tune file of configs/ and for region and margins on the scenarios (docs/python.md),
with options that keep each campaign to seconds: a shard of each sweep, a few region directions,
coarse margins, tunings of a few evaluations. The CLI's files are read back here as text."""
import json

import pytest

import ofc
from conftest import CONFIGS, SCENARIOS, SWEEPS, TUNES, assert_columns_match_csv, cli, cli_error, load_json, same_bits


def dumps(d):
    return json.dumps(d, sort_keys=True)


# A slice of each sweep of about 20 runs (the period sweep's runs are long: fewer).
SHARDS = {"sweep_spacecraft_gains": "3/20", "sweep_spacecraft_period": "5/60"}


@pytest.mark.parametrize("cfg", SWEEPS, ids=lambda p: p.stem)
def test_sweep(cfg, tmp):
    shard = SHARDS[cfg.stem]
    cli("sweep", cfg, "--csv", tmp / "s.csv", "--shard", shard, "-j", 2, "-q")
    r = ofc.sweep(cfg, shard=shard, jobs=2)
    assert r["runs"] == len(r["columns"]["status"]) > 0
    assert_columns_match_csv(r["columns"], tmp / "s.csv")


def test_sweep_check_predict(tmp):
    cfg = CONFIGS / "sweep_spacecraft_gains.json"
    cli("sweep", cfg, "--csv", tmp / "s.csv", "--shard", "7/100", "--check", "--predict", "-q")
    r = ofc.sweep(cfg, shard="7/100", check=True, predict=True, jobs=1)
    assert "spectral_radius" in r["columns"] and "predicted_chatter" in r["columns"]
    assert_columns_match_csv(r["columns"], tmp / "s.csv")


# Output feedback (region refuses the others: the same InputError both ways).
# Runs of 0.5 s (t_final): the arms' runs are the slow ones (about 1 s of CPU each at 3 s).
REGION = ["--directions", 2, "--slice-directions", 2, "--resolution", 0.3, "--t-final", 0.5, "-j", 2]


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
def test_region(cfg, tmp):
    files = ["--csv", tmp / "r.csv", "--json", tmp / "r.json", "--slice-csv", tmp / "rs.csv"]
    p = cli("region", cfg, *REGION, *files, "-q")
    if p.returncode == 2:
        with pytest.raises(ofc.InputError) as e:
            ofc.region(cfg, directions=2, slice_directions=2, resolution=0.3, t_final=0.5, jobs=2)
        assert str(e.value) == cli_error(p)
        return
    r = ofc.region(cfg, directions=2, slice_directions=2, resolution=0.3, t_final=0.5, jobs=2)
    assert_columns_match_csv(r.pop("radii"), tmp / "r.csv")
    assert_columns_match_csv(r.pop("slice_radii"), tmp / "rs.csv")
    expected = load_json(tmp / "r.json")
    del expected["csv"], expected["slice"]["csv"]  # the files the module does not write
    assert dumps(r) == dumps(expected)


# The spacecraft with and without an actuator, a formation, an arm and a joint-space arm.
MARGINS = ["spacecraft_output_feedback", "spacecraft_actuated", "formation_two_spacecraft",
           "manipulator_output_feedback", "panda_joint_passivity_difference"]


@pytest.mark.parametrize("name", MARGINS)
def test_margins(name, tmp):
    cfg = CONFIGS / f"{name}.json"
    opts = dict(seeds=1, resolution=0.5, max_factor=4.0, t_final=0.4)
    cli("margins", cfg, "--seeds", 1, "--resolution", 0.5, "--max-factor", 4, "--t-final", 0.4, "-j", 2,
        "--csv", tmp / "m.csv", "--json", tmp / "m.json")
    r = ofc.margins(cfg, jobs=2, **opts)
    assert_columns_match_csv(r.pop("curves"), tmp / "m_curves.csv")
    expected = load_json(tmp / "m.json")
    del expected["csv"], expected["curves_csv"]
    assert dumps(r) == dumps(expected)


@pytest.mark.parametrize("cfg", TUNES, ids=lambda p: p.stem)
def test_tune(cfg, tmp, monkeypatch):
    doc = load_json(cfg)
    doc["max_evals"] = 3  # a short tuning: the same NLopt steps both ways
    doc["base"] = str(CONFIGS / doc["base"])
    doc["seeds"] = doc["seeds"][:1]
    doc["holdout_seeds"] = doc.get("holdout_seeds", [9])[:1]
    path = tmp / cfg.name
    path.write_text(json.dumps(doc))
    monkeypatch.chdir(tmp)  # the tuned scenario's robot paths: relative to its folder / the current one
    cli("tune", path.name, "--out", "tuned.json", "--evaluations", "e.csv", "-j", 2, "-q")
    r = ofc.tune(path.name, jobs=2)
    assert_columns_match_csv(r["evaluations"], tmp / "e.csv")
    if r["scenario"] is None:
        assert not (tmp / "tuned.json").exists()
    else:
        assert dumps(r["scenario"]) == dumps(load_json(tmp / "tuned.json"))
    # and as a dict, named by base_dir: the same evaluations
    d = ofc.tune(doc, jobs=2, base_dir=tmp)
    assert list(d["evaluations"]) == list(r["evaluations"])
    for name, a in r["evaluations"].items():
        b = d["evaluations"][name]
        assert same_bits(a, b) if a.dtype.kind == "f" else a.tolist() == b.tolist(), name
