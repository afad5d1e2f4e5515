"""docs/python.md's worked example runs as written (from the repository's folder) and draws its
figure; the metrics it prints are the CLI's. Seen failing when the page's block named a column
`eps_1` (KeyError)."""
import json
import re
import subprocess
import sys

from conftest import SOURCE, cli


def test_worked_example(tmp):
    text = (SOURCE / "docs" / "python.md").read_text()
    block = re.search(r"## Worked example.*?```python\n(.*?)```", text, re.S).group(1)
    code = block.replace('savefig("spacecraft_comparison.png"', f'savefig({str(tmp / "fig.png")!r}')
    p = subprocess.run([sys.executable, "-c", code], cwd=SOURCE, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (tmp / "fig.png").stat().st_size > 10000
    for line in p.stdout.splitlines():
        name, status, _, rms_att, _, chatter = line.split()
        cli("simulate", SOURCE / "configs" / f"{name}.json", "--csv", tmp / "r.csv", "--metrics", tmp / "m.json", "-q")
        m = json.loads((tmp / "m.json").read_text())
        assert (status, float(rms_att), float(chatter)) == (m["status"], m["rms_att"], m["chatter"])
    assert len(p.stdout.splitlines()) == 2
