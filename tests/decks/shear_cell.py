"""Helpers for the shear-cell deck tests: prepare a packing once, write a
parameter file, run examples/shear_cell/in.shear_cell."""
from pathlib import Path

from lmprun import REPO, run_deck, workdir
from meltable_post.packing import shear_cell
from meltable_post.params import deck_variables, shear_cell_params

STOCK = REPO / "examples" / "stock_shear"
DECK = REPO / "examples" / "shear_cell" / "in.shear_cell"


def prepare(name, seed=3, **geometry):
    wd = workdir(name)
    geo = shear_cell(str(wd / "shear.data"), seed=seed, **geometry)
    run_deck(STOCK / "in.prepare", 1, wd, {"deckdir": STOCK, "area": geo["area"], "ntop": geo["n_wall"],
                                           "data": "shear.data", "prepared": "prepared.data"},
             log="log.prepare")
    return wd, geo


def write_params(path, overrides, nsteps, thermo_every, dump_every, **targets):
    p = shear_cell_params(**targets)
    p.update(overrides)
    Path(path).write_text(deck_variables(p, nsteps, thermo_every, dump_every))
    return p


def run_cell(wd, nranks, params="params.in", deck=DECK, log="log.cell", out="cell"):
    return run_deck(deck, nranks, wd, {"data": "prepared.data", "params": params, "out": out}, log=log)
