"""Helpers for the fix melt/layer deck tests: write grains, run in.thermal,
read its per-atom dumps."""
from pathlib import Path

import numpy as np

from lmprun import REPO, run_deck
from meltable_post.packing import Grain, write_data

DECK = REPO / "tests" / "decks" / "in.thermal"


def read_dumps(path):
    """All snapshots of a dump custom file: list of (step, array sorted by id)."""
    out, lines, k = [], Path(path).read_text().splitlines(), 0
    while k < len(lines):
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        rows = np.array([[float(w) for w in l.split()] for l in lines[k + 9:k + 9 + n]]).reshape(n, -1)
        out.append((step, rows))
        k += 9 + n
    return out


def run_thermal(wd, grains, nranks, init_lines, box, props="", velocities=None, stage2="",
                **variables):
    wd = Path(wd)
    (wd / "stage2.in").write_text(stage2 + "\n")
    write_data(str(wd / "grains.data"), grains, box, ntypes=1, velocities=velocities)
    (wd / "init.in").write_text("\n".join(init_lines) + "\n")
    (wd / "props.in").write_text(props + "\n")
    v = dict(data="grains.data", init="init.in", props="props.in", state="state", stage2="stage2.in",
             **variables)
    blocks, text, proc = run_deck(DECK, nranks, wd, v)
    return blocks, read_dumps(wd / "state")
