"""The command line shared by the plot scripts whose make_figures(json_path) the report also
imports (scripts/plot_loop.py, scripts/plot_certify.py): JSON [--out DIR] writes each figure as
DIR/<stem>_<k>.png (DIR: the JSON's folder by default) and prints its path."""
import argparse
import os


def main(description, make_figures, before=None):
    """Parses the command line; `before(json_path)` prints a table first, when given."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("json")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or os.path.dirname(os.path.abspath(a.json))
    os.makedirs(out, exist_ok=True)
    base = os.path.basename(a.json)[: -len(".json")]
    if before:
        before(a.json)
    for k, (_, fig) in enumerate(make_figures(a.json)):
        path = os.path.join(out, f"{base}_{k + 1}.png")
        fig.savefig(path, dpi=100)
        print(path)
