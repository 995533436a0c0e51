"""Helpers for the fix melt/layer deck tests: write grains, run in.thermal,
read its per-atom dumps."""
from pathlib import Path

from meltable_post.readers.dump import read_dump
from meltable_post.drivers.packing import write_data
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.thermal"


def run_thermal(wd, grains, nranks, init_lines, box, props="", velocities=None, stage2="",
                **variables):
    """Run in.thermal; return (thermo blocks, snapshots of its state dump,
    rows sorted by id: id x y z vx vy vz fx fy fz f_Temp f_meltThickness f_meltVolume)."""
    wd = Path(wd)
    (wd / "stage2.in").write_text(stage2 + "\n")
    write_data(str(wd / "grains.data"), grains, box, ntypes=1, velocities=velocities)
    (wd / "init.in").write_text("\n".join(init_lines) + "\n")
    (wd / "props.in").write_text(props + "\n")
    v = dict(data="grains.data", init="init.in", props="props.in", state="state", stage2="stage2.in",
             **variables)
    blocks, text, proc = run_deck(DECK, nranks, wd, v)
    return blocks, read_dump(wd / "state")
