"""Helpers for the shear-cell deck tests: prepare a packing once, write a
parameter file, run examples/shear_cell/in.shear_cell."""
from pathlib import Path

from lmprun import workdir
from meltable_post.params import deck_variables, shear_cell_params
from meltable_post.plot_cell import HEAT, WALL  # noqa: F401  (the outputs of the deck's fixes)
from meltable_post.run import REPO, prepare_shear_cell, run_deck

DECK = REPO / "examples" / "shear_cell" / "in.shear_cell"


def prepare(name, seed=3, **geometry):
    wd = workdir(name)
    geo, _ = prepare_shear_cell(wd, seed, **geometry)
    return wd, geo


def write_params(path, overrides, nsteps, thermo_every, dump_every, **targets):
    p = shear_cell_params(**targets)
    p.update(overrides)
    Path(path).write_text(deck_variables(p, nsteps, thermo_every, dump_every))
    return p


def run_cell(wd, nranks, params="params.in", deck=DECK, log="log.cell", out="cell", restart_every=0,
             data="prepared.data", **variables):
    """Run the deck in wd.  restart_every=0 (the default here): one run, no
    restart files, one thermo block; None: the deck's own default.  Other
    keywords are deck variables (None leaves one out)."""
    v = {"data": data, "params": params, "out": out, "restart_every": restart_every, **variables}
    return run_deck(deck, nranks, wd, {k: x for k, x in v.items() if x is not None}, log=log)
