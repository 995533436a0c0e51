"""The pair loop's specialised paths give the general path's trajectories to the last bit, in a
melting, bonding shear cell (examples/shear_cell/in.shear_cell).

The pair loop (docs/architecture.md, "The contact") evaluates a pair with a bond record through
compute_pair<PATH_RECORD> and a touching pair without one through <PATH_WET> (melt on a grain) or
<PATH_DRY> (no melt), in which the compiler drops the step's switches (and the bond, friction or
melt branches that cannot be taken), unless `contact_output yes` asks for every history slot: then
every pair takes the general path.  The two runs must agree bit for bit.  Oracle: the general path
of the same executable, which tests/decks/test_meltable_vs_stock.py compares with stock LIGGGHTS
for dry pairs and the tests of the contact models with closed forms for melt and bonds.  The cell
is the short run of test_rank_invariance.py (the paper preset, theta_m - theta_0 = 0.01: grains
melt from step ~200 and weld); the test asks that melt-involved contacts and bonds were there, so
that every specialised path ran.  A change of 1e-13 in the wet path's viscous force (checked once
by hand) fails it.
"""
import numpy as np
import pytest

from meltable_post.readers.dump import read_last
from shear_cell import DECK, HEAT, prepare, run_cell, write_params

STEPS = 2000
DTHETA_M = 0.01
PAIR = "pair_style      gran model meltable tangential history"


@pytest.fixture(scope="module")
def runs():
    wd, _ = prepare("pair_paths")
    write_params(wd / "params.in", {"theta_m": DTHETA_M}, STEPS, 100, STEPS, h_over_delta=3.0, G=1.0, M=0.5)
    text = DECK.read_text()
    assert text.count(PAIR) == 1, "the shear deck's pair_style changed"
    (wd / "in.general").write_text(text.replace(PAIR, PAIR + " contact_output yes"))
    out = {}
    for tag, deck in (("fast", DECK), ("general", wd / "in.general")):
        blocks, _, _ = run_cell(wd, 1, deck=deck, out=tag, log=f"log.{tag}")
        out[tag] = (blocks[-1], read_last(wd / f"{tag}.grains"))
    return out


def test_cell_melts_and_bonds(runs):
    thermo, state = runs["fast"]
    assert state.step == STEPS
    assert thermo[HEAT("melt_contacts")].max() > 50, "too few melt-involved contacts"
    assert thermo[HEAT("bonds")].max() > 20, "too few bonds"


def test_specialised_paths_are_the_general_path_to_the_bit(runs):
    (th_fast, fast), (th_general, general) = runs["fast"], runs["general"]
    fast, general = fast.sorted_by("id"), general.sorted_by("id")
    np.testing.assert_array_equal(fast["id"], general["id"])
    for cols in (("x", "y", "z"), ("vx", "vy", "vz"), ("f_Temp",), ("f_meltThickness",)):
        np.testing.assert_array_equal(fast.cols(*cols), general.cols(*cols), err_msg=str(cols))
    for name in ("heat_generated", "bonds_formed", "bonds_melted", "latent"):
        np.testing.assert_array_equal(th_fast[HEAT(name)], th_general[HEAT(name)], err_msg=name)
