"""fix melt/layer's keyword `ledger no` leaves out the energy ledger's two elastic items (outputs 16,
melt_elastic_release, and 18, stiffness_elastic_release, with the pair style's stiffnessPower) and
changes nothing else: in a melting, bonding shear cell (examples/shear_cell/in.shear_cell, the
short run of test_pair_paths.py) the runs with `ledger yes` and `ledger no` give the same
positions, velocities, temperatures, melt and every other output to the last bit.  Oracle: the
`ledger yes` run, whose ledger tests/decks/test_shear_cell_ledger.py and test_energy_ledger.py
close against independently computed energies; here its items 16 and 18 must be non-zero (so
that the switch had something to leave out) and the other run's per-grain stiffnessPower zero.
"""
import numpy as np
import pytest

from meltable_post.readers.dump import read_last
from meltable_post.readers.outputs import MELT_LAYER
from shear_cell import DECK, HEAT, prepare, run_cell, write_params

STEPS = 2000
LEDGER_ONLY = ("melt_elastic_release", "stiffness_elastic_release")
THERMO = "thermo_style    custom step time"
STIFFNESS = "compute smax all reduce max f_stiffnessPower\ncompute smin all reduce min f_stiffnessPower\n"


FORMAT = "thermo_modify   format float %.15g"


def deck_with_outputs(text, names):
    """The deck with every named fix melt/layer output and the range of stiffnessPower in its
    thermo, written to the last bit (%.17g)."""
    assert text.count(THERMO) == 1 and text.count(FORMAT) == 1, "the shear deck's thermo changed"
    cols = HEAT.refs(*names)
    return (text.replace(THERMO, STIFFNESS + THERMO + f" c_smax c_smin {cols}")
            .replace(FORMAT, "thermo_modify   format float %.17g"))


@pytest.fixture(scope="module")
def runs():
    wd, _ = prepare("ledger_switch")
    write_params(wd / "params.in", {"theta_m": 0.01}, STEPS, 100, STEPS, h_over_delta=3.0, G=1.0, M=0.5)
    text = DECK.read_text()
    shared = [n for n in MELT_LAYER.names if n not in LEDGER_ONLY]
    (wd / "in.yes").write_text(deck_with_outputs(text, MELT_LAYER.names))
    (wd / "in.no").write_text(deck_with_outputs(text, shared))
    out = {}
    for tag in ("yes", "no"):
        blocks, _, _ = run_cell(wd, 1, deck=wd / f"in.{tag}", out=tag, log=f"log.{tag}", ledger=tag)
        out[tag] = (blocks[-1], read_last(wd / f"{tag}.grains"))
    return out, shared


def test_the_cell_melts_bonds_and_books_the_ledger(runs):
    out, _ = runs
    yes, state = out["yes"]
    assert state.step == STEPS
    assert yes[HEAT("melt_contacts")].max() > 50 and yes[HEAT("bonds")].max() > 20
    for name in LEDGER_ONLY:
        assert np.abs(yes[HEAT(name)]).max() > 0, name
    assert yes["smin"].min() < 0 < yes["smax"].max()


def test_ledger_no_changes_nothing_else(runs):
    out, shared = runs
    (th_yes, yes), (th_no, no) = out["yes"], out["no"]
    yes, no = yes.sorted_by("id"), no.sorted_by("id")
    np.testing.assert_array_equal(yes["id"], no["id"])
    for cols in (("x", "y", "z"), ("vx", "vy", "vz"), ("f_Temp",), ("f_meltThickness",)):
        np.testing.assert_array_equal(yes.cols(*cols), no.cols(*cols), err_msg=str(cols))
    for col in ["Step", "Time"] + [HEAT(n) for n in shared]:
        np.testing.assert_array_equal(th_yes[col], th_no[col], err_msg=col)
    assert np.all(th_no["smin"] == 0) and np.all(th_no["smax"] == 0)
