"""ofc.simulate, ofc.check and ofc.export give what the CLI writes, bit for bit, for every scenario
of configs/ (docs/python.md). The CLI is the oracle: its files are read back here as text,
independently of the module's conversion. Where the CLI refuses a scenario (exit 2), the module
raises ofc.InputError with the same message.

Seen failing on deliberate breaks: the simulate columns viewed with a stride of one column too
few (every column but t differs); check_json_text with its rho rounded to float (check differs
on every output-feedback config); the module's export swapping header and source."""
import json

import pytest

import ofc
from conftest import SCENARIOS, CONFIGS, assert_columns_match_csv, cli, cli_error, load_json


def dumps(d):
    return json.dumps(d, sort_keys=True)  # float repr: -0.0 and every last bit are told apart


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
def test_simulate(cfg, tmp):
    p = cli("simulate", cfg, "--csv", tmp / "run.csv", "--metrics", tmp / "m.json", "-q")
    r = ofc.simulate(cfg)
    assert r["status"] == load_json(tmp / "m.json")["status"]
    assert (p.returncode == 0) == r["ok"]
    assert dumps(r["metrics"]) == dumps(load_json(tmp / "m.json"))
    assert_columns_match_csv(r["columns"], tmp / "run.csv")
    assert r["rows"] == len(r["columns"]["t"])


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
def test_check(cfg, tmp):
    p = cli("check", cfg, "--json", tmp / "c.json")
    if p.returncode == 2:
        with pytest.raises(ofc.InputError) as e:
            ofc.check(cfg)
        assert str(e.value) == cli_error(p)
        return
    r = ofc.check(cfg)
    assert dumps(r) == dumps(load_json(tmp / "c.json"))
    assert r["conditions_hold"] == (p.returncode == 0)


def test_check_at_rho(tmp):
    cfg = CONFIGS / "spacecraft_output_feedback.json"
    cli("check", cfg, "--rho", "0.3", "--json", tmp / "c.json")
    assert dumps(ofc.check(cfg, rho=0.3)) == dumps(load_json(tmp / "c.json"))


@pytest.mark.parametrize("cfg", SCENARIOS, ids=lambda p: p.stem)
@pytest.mark.parametrize("precision", ["double", "float"])
def test_export(cfg, precision, tmp):
    p = cli("export", cfg, "--out", tmp, "--precision", precision, "--prefix", "t_", "-q")
    if p.returncode == 2:
        with pytest.raises(ofc.InputError) as e:
            ofc.export(cfg, precision=precision, prefix="t_")
        assert str(e.value) == cli_error(p)
        return
    r = ofc.export(cfg, precision=precision, prefix="t_")
    assert (r["header_name"], r["source_name"]) == ("t_controller.h", "t_controller.c")
    assert r["header"] == (tmp / r["header_name"]).read_text()
    assert r["source"] == (tmp / r["source_name"]).read_text()


def test_trace(tmp):
    cfg = CONFIGS / "spacecraft_output_feedback.json"
    cli("simulate", cfg, "--csv", tmp / "run.csv", "--trace", tmp / "trace.csv", "-q")
    r = ofc.simulate(cfg, trace=True)
    assert_columns_match_csv(r["trace"], tmp / "trace.csv")
    assert_columns_match_csv(r["columns"], tmp / "run.csv")  # a traced run is the same run
