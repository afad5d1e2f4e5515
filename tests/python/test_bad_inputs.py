"""Bad input thrown at every function of the module: each raises ofc.InputError (a ValueError)
naming the file and the key path, or TypeError for an argument of the wrong Python type, and
never crashes the interpreter; a run that fails is a result with its status."""
import copy
import json

import pytest

import ofc
from conftest import CONFIGS

SPACECRAFT = CONFIGS / "spacecraft_output_feedback.json"
PASSIVITY = CONFIGS / "spacecraft_passivity_filter.json"
SWEEP = CONFIGS / "sweep_spacecraft_gains.json"
TUNE = CONFIGS / "tune_spacecraft.json"
DESIGN = CONFIGS / "design_spacecraft.json"


def doc(path):
    with open(path) as f:
        return json.load(f)


SCENARIO_FUNCTIONS = {
    "simulate": lambda s, **k: ofc.simulate(s, **k),
    "check": lambda s, **k: ofc.check(s, **k),
    "export": lambda s, **k: ofc.export(s, **k),
    "region": lambda s, **k: ofc.region(s, directions=1, slice_directions=0, **k),
    "margins": lambda s, **k: ofc.margins(s, seeds=1, resolution=0.9, max_factor=2.0, t_final=0.2, **k),
    "certify": lambda s, **k: ofc.certify(s, linear_only=True, **k),
    "loop": lambda s, **k: ofc.loop(s, points=16, **k),
}
CAMPAIGN_FUNCTIONS = {
    "sweep": lambda s, **k: ofc.sweep(s, shard="1/400", **k),
    "tune": lambda s, **k: ofc.tune(s, **k),
    "design": lambda s, **k: ofc.design(s, **k),
}
ALL = {**SCENARIO_FUNCTIONS, **CAMPAIGN_FUNCTIONS}


def test_input_error_is_a_value_error():
    assert issubclass(ofc.InputError, ValueError)


@pytest.mark.parametrize("name", ALL)
def test_missing_file(name, tmp):
    with pytest.raises(ofc.InputError) as e:
        ALL[name](tmp / "missing.json")
    assert e.value.file == str(tmp / "missing.json")
    assert str(tmp / "missing.json") in str(e.value)


@pytest.mark.parametrize("name", ALL)
def test_syntax_error(name, tmp):
    (tmp / "bad.json").write_text('{"name": "x",\n  "system": }')
    with pytest.raises(ofc.InputError) as e:
        ALL[name](tmp / "bad.json")
    assert e.value.file == str(tmp / "bad.json") and "line 2" in str(e.value)


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("arg", [None, 3, 2.5, b"configs/x.json", ["a"], object()])
def test_wrong_type(name, arg):
    with pytest.raises(TypeError):
        ALL[name](arg)


@pytest.mark.parametrize("name", SCENARIO_FUNCTIONS)
def test_scenario_dict_errors(name):
    d = doc(SPACECRAFT)
    d["controller"]["Kq"] = 1  # an unknown key
    with pytest.raises(ofc.InputError) as e:
        SCENARIO_FUNCTIONS[name](d)
    assert (e.value.file, e.value.key_path) == ("<dict>", "controller.Kq")
    d = doc(SPACECRAFT)
    d["controller"]["Kp"] = float("nan")  # JSON has no NaN
    with pytest.raises(ofc.InputError) as e:
        SCENARIO_FUNCTIONS[name](d)
    assert e.value.key_path == "controller.Kp" and "finite" in str(e.value)
    d = doc(SPACECRAFT)
    d["initial"]["attitude_error"][0][1] = {1, 2}  # not a JSON value
    with pytest.raises(ofc.InputError) as e:
        SCENARIO_FUNCTIONS[name](d)
    assert e.value.key_path == "initial.attitude_error[0][1]" and "set" in str(e.value)
    d = doc(SPACECRAFT)
    d["system"][3] = "x"  # a key that is not a str
    with pytest.raises(ofc.InputError) as e:
        SCENARIO_FUNCTIONS[name](d)
    assert e.value.key_path == "system"


@pytest.mark.parametrize("name", ["sweep", "tune"])
def test_campaign_dict_errors(name, tmp):
    d = doc(SWEEP if name == "sweep" else TUNE)
    with pytest.raises(ofc.InputError) as e:  # `base` relative to the current directory: not there
        CAMPAIGN_FUNCTIONS[name](d, base_dir=tmp)
    assert (e.value.file, e.value.key_path) == (str(tmp / "<dict>"), "base")
    d["seeds"] = [1, -2]
    with pytest.raises(ofc.InputError) as e:
        CAMPAIGN_FUNCTIONS[name](d, base_dir=CONFIGS)
    assert e.value.key_path == "seeds[1]"


def test_base_dir_with_a_path():
    with pytest.raises(ofc.InputError) as e:
        ofc.check(SPACECRAFT, base_dir=CONFIGS)
    assert (e.value.file, e.value.key_path) == ("arguments", "base_dir")


BAD_ARGUMENTS = [
    ("check", dict(rho=0.0), "rho"), ("check", dict(rho=1.0), "rho"), ("check", dict(rho=float("nan")), "rho"),
    ("export", dict(precision="half"), "precision"),
    ("region", dict(directions=0), "directions"), ("region", dict(tolerance=-1.0), "tolerance"),
    ("region", dict(resolution=0.0), "resolution"), ("region", dict(min_scale=2.0, max_scale=1.0), "min_scale"),
    ("region", dict(t_final=-1.0), "t_final"), ("region", dict(slice=(1, 1)), "slice"),
    ("region", dict(slice=(0, 2)), "slice"), ("region", dict(slice=(1, 99)), "slice"),
    ("region", dict(slice_directions=-1), "slice_directions"), ("region", dict(jobs=-1), "jobs"),
    ("margins", dict(seeds=0), "seeds"), ("margins", dict(rms_factor=0.0), "rms_factor"),
    ("margins", dict(max_factor=1.0), "max_factor"), ("margins", dict(t_final=0.0), "t_final"),
    ("margins", dict(resolution=float("inf")), "resolution"), ("margins", dict(jobs=-3), "jobs"),
    ("simulate", dict(progress=5), "progress"),
    ("certify", dict(noise_sigmas=0.0), "noise_sigmas"), ("certify", dict(noise_sigmas=float("inf")), "noise_sigmas"),
    ("loop", dict(skew=1.5), "skew"), ("loop", dict(skew=float("nan")), "skew"), ("loop", dict(points=15), "points"),
]


@pytest.mark.parametrize("name,kwargs,key", BAD_ARGUMENTS, ids=lambda x: str(x))
def test_bad_arguments(name, kwargs, key):
    f = {"simulate": ofc.simulate, "check": ofc.check, "export": ofc.export, "region": ofc.region, "margins": ofc.margins,
         "certify": ofc.certify, "loop": ofc.loop}[name]
    with pytest.raises(ofc.InputError) as e:
        f(SPACECRAFT, **kwargs)
    assert (e.value.file, e.value.key_path) == ("arguments", key), str(e.value)


@pytest.mark.parametrize("shard", ["", "1", "0/2", "3/2", "1/0", "a/b", "1/2/3", "-1/2", "1/2x"])
def test_bad_shard(shard):
    with pytest.raises(ofc.InputError) as e:
        ofc.sweep(SWEEP, shard=shard)
    assert e.value.key_path == "shard"


def test_bad_jobs():
    for f in (lambda: ofc.sweep(SWEEP, jobs=-1), lambda: ofc.tune(TUNE, jobs=-1), lambda: ofc.design(DESIGN, jobs=-1)):
        with pytest.raises(ofc.InputError) as e:
            f()
        assert e.value.key_path == "jobs"


@pytest.mark.parametrize("name", ["check", "region"])
def test_not_output_feedback(name):
    with pytest.raises(ofc.InputError) as e:
        SCENARIO_FUNCTIONS[name](PASSIVITY)
    assert e.value.key_path == "controller.type"


def test_wrong_keyword_types():
    with pytest.raises(TypeError):
        ofc.region(SPACECRAFT, directions="many")
    with pytest.raises(TypeError):
        ofc.sweep(SWEEP, shard=3)
    with pytest.raises(TypeError):
        ofc.check(SPACECRAFT, 0.3)  # keyword-only
    with pytest.raises(TypeError):
        ofc.region(SPACECRAFT, seed=-1)


def test_failed_run_is_a_result():
    d = doc(SPACECRAFT)
    d["simulation"] = {"t_final": 3.0, "max_steps": 5}  # too few integrator steps for a sample
    try:
        r = ofc.simulate(d)
    except ofc.InputError:  # if max_steps is not a key of this build, a diverging run instead
        d = doc(SPACECRAFT)
        d["controller"]["Kp"] = 1e12
        d["simulation"]["t_final"] = 0.5
        r = ofc.simulate(d)
    assert not r["ok"] and r["status"] != "ok" and r["metrics"]["status"] == r["status"]


def test_callback_exception_is_raised_after_the_run():
    def progress(done, total):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        ofc.simulate(SPACECRAFT, progress=progress)
    with pytest.raises(RuntimeError, match="stop here"):  # a campaign stops starting runs
        ofc.sweep(SWEEP, shard="1/40", jobs=2, progress=progress)


def leaves(d, path=()):
    if isinstance(d, dict):
        for k, v in d.items():
            yield from leaves(v, path + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield from leaves(v, path + (i,))
    else:
        yield path


def with_value(d, path, v):
    d = copy.deepcopy(d)
    node = d
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = v
    return d


@pytest.mark.parametrize("name", ["simulate", "check", "export", "certify", "loop"])
def test_every_leaf_replaced(name):
    """Every value of the spacecraft scenario replaced by values of other types and signs: an
    InputError or a result, never another exception."""
    base = doc(SPACECRAFT)
    base["simulation"]["t_final"] = 0.05
    f = SCENARIO_FUNCTIONS[name]
    outcomes = {"result": 0, "input error": 0}
    for path in leaves(base):
        for v in ["text", -1, 0, [], {}, None, True, 1e308, [[1, 2], [3]]]:
            if path == ("simulation", "t_final") and v == 1e308:
                continue  # valid input: a run of 1e308 s, which simulate would carry out (for hours)
            try:
                f(with_value(base, path, v))
                outcomes["result"] += 1
            except ofc.InputError as e:
                assert e.file == "<dict>"
                outcomes["input error"] += 1
    assert outcomes["input error"] > 0 and outcomes["result"] > 0
