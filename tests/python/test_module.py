"""The module's own promises (docs/python.md): __version__ is `ofc --version`'s; simulate's
columns view one buffer the library filled (no copy) that outlives the result dict; a dict
scenario runs as its file does, its robot paths resolved against base_dir; runs release the GIL
(another Python thread runs meanwhile); progress is called from the run, in order, and last at the end."""
import json
import threading
import time

import numpy as np
import pytest

import ofc
from conftest import CONFIGS, cli, same_bits

SPACECRAFT = CONFIGS / "spacecraft_output_feedback.json"
ARM = CONFIGS / "manipulator_output_feedback.json"
JOINT = CONFIGS / "panda_joint_output_feedback.json"


def test_version_is_the_cli_s():
    assert "ofc " + ofc.__version__ == cli("--version").stdout.strip()


def test_columns_are_views_of_one_buffer():
    r = ofc.simulate(SPACECRAFT)
    cols = list(r["columns"].values())
    t = r["columns"]["t"]
    # Not copies: every column is a strided view of the same base object (the capsule's buffer),
    # its stride one row of the table.
    assert all(c.base is t.base and c.base is not None for c in cols)
    assert all(c.strides == (8 * len(cols),) for c in cols)
    assert np.shares_memory(cols[0], cols[1]) is False  # distinct columns do not overlap...
    assert np.byte_bounds(cols[1])[0] - np.byte_bounds(cols[0])[0] == 8  # ...and are side by side
    # t is the time: strictly increasing from 0 to t_final (3 s in this scenario), also once the
    # result dict is gone (the views keep the buffer)
    del r, cols
    import gc
    gc.collect()
    assert t[0] == 0.0 and abs(t[-1] - 3.0) < 1e-12 and np.all(np.diff(t) > 0)


@pytest.mark.parametrize("cfg", [SPACECRAFT, ARM, JOINT], ids=lambda p: p.stem)
def test_dict_runs_as_its_file(cfg):
    with open(cfg) as f:
        d = json.load(f)
    a = ofc.simulate(cfg)
    b = ofc.simulate(d, base_dir=CONFIGS)  # robot files relative to configs/, as in the file
    assert list(a["columns"]) == list(b["columns"])
    assert all(same_bits(a["columns"][k], b["columns"][k]) for k in a["columns"])
    assert a["metrics"] == b["metrics"]


def test_dict_paths_relative_to_the_current_directory(monkeypatch):
    with open(ARM) as f:
        d = json.load(f)
    monkeypatch.chdir(CONFIGS)  # no base_dir: relative to the current directory
    assert ofc.simulate(d)["ok"]
    monkeypatch.chdir(CONFIGS.parent)
    with pytest.raises(ofc.InputError) as e:
        ofc.simulate(d)
    assert e.value.file == "robots/comau_smart3s_proxy.json"  # looked for beside the current directory


def test_the_gil_is_released():
    """A Python thread counts while a run proceeds in another: with the GIL held for the whole
    run, the counting thread would stall for its length (its largest gap ~ the run's time).
    Seen failing with the gil_scoped_release of without_gil() removed (largest gap 0.7 s of a
    0.7 s run). The run is the Panda preset held at rest for 3 x its length (t_final 18 s, about
    0.6 s on an idle machine): no assertion on its time, only that a stall of half of it, whatever
    it is, did not happen; the counting thread sleeps 1 ms, so its gaps are milliseconds unless
    the GIL is held."""
    with open(JOINT) as f:
        d = json.load(f)
    d["simulation"]["t_final"] = 18.0
    result = {}
    worker = threading.Thread(target=lambda: result.update(r=ofc.simulate(d, base_dir=CONFIGS)))
    gaps, last = [], time.perf_counter()
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
        time.sleep(0.001)
    worker.join()
    run = result["r"]["stats"]["seconds"]
    assert result["r"]["ok"]
    assert max(gaps) < 0.5 * run, (max(gaps), run)


def test_progress_is_called_in_order():
    calls = []
    r = ofc.simulate(SPACECRAFT, progress=lambda t, T: calls.append((t, T)))
    assert calls and calls[-1] == (3.0, 3.0)
    assert all(T == 3.0 for _, T in calls)
    assert [t for t, _ in calls] == sorted(t for t, _ in calls)
    done = []
    s = ofc.sweep(CONFIGS / "sweep_spacecraft_gains.json", shard="1/40", jobs=2, progress=lambda d, n: done.append((d, n)))
    assert done[-1] == (s["runs"], s["runs"])  # the last one is always reported
    assert [d for d, _ in done] == sorted(d for d, _ in done)
