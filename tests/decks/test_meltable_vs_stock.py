"""With no melt and no bonds, `pair_style gran model meltable` is the stock
Hertz/history contact (docs/model.md section 3): on the same sheared dense deck it
must give the trajectories of stock `gran model hertz tangential history`.

Oracle: stock LIGGGHTS itself, run in the same test.  Tolerance: largest
position difference 1e-9 of the mean diameter, on 1 and 2 ranks (each rank
count compared with stock on 1 rank).  The deck has > 500 grains, runs
4,000 steps and has many contacts sliding at the Coulomb limit.

The same with neigh_modify contact_distance_factor 1.2: pairs apart within 1.2 (R_i + R_j)
are "close", and stock clears their tangential spring at every step (surfacesClose); the
package must do the same (stock's own runs with and without the factor differ, so the
comparison sees it).

The pair loop evaluates a dry pair without bond record through a
specialisation of its sub-models (compute_pair<PATH_DRY>) unless
`contact_output yes` asks for every slot: the two must give the same
trajectories to the last bit (the specialisation drops only branches that
cannot be taken; tests/decks/test_pair_paths.py does the same for a melting
cell).
"""
import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_last_contacts
from meltable_post.readers.dump import read_last
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck

FINAL = REPO / "tests" / "decks" / "in.final_state"
# the compute whose ids and forces in.final_state dumps (in.shear includes in.common); only the
# columns before the history are dumped, the same for the stock and the meltable contact
CONTACTS = deck_keywords(STOCK_SHEAR / "in.common")
NSHEAR = 4000
MU = 0.5
# neigh_modify contact_distance_factor of the "close" runs: pairs within 1.2 (R_i + R_j) that do
# not touch are "close", and stock clears their tangential spring each step (surfacesClose)
CLOSE_FACTOR = 1.2


@pytest.fixture(scope="module")
def runs():
    wd = workdir("meltable_vs_stock")
    geo, common = prepare_shear_cell(wd, seed=7)
    out = {}
    # (model, ranks, pair_style keywords, contact_distance_factor)
    for model, nranks, extra, cdf in (("hertz", 1, "", None), ("meltable", 1, "", None), ("meltable", 2, "", None),
                                      ("meltable", 1, "contact_output yes", None),
                                      ("hertz", 1, "", CLOSE_FACTOR), ("meltable", 1, "", CLOSE_FACTOR),
                                      ("meltable", 2, "", CLOSE_FACTOR)):
        tag = f"{model}.{nranks}" + (".general" if extra else "") + (".close" if cdf else "")
        variables = dict(common, deck=STOCK_SHEAR / "in.shear", data="prepared.data", model=model,
                         nshear=NSHEAR, thermo_every=500, state=f"state.{tag}", contacts=f"contacts.{tag}")
        if extra:
            variables["pair_extra"] = extra
        if cdf:
            variables["contact_distance_factor"] = cdf
        run_deck(FINAL, nranks, wd, variables, log=f"log.{tag}")
        # state: in.final_state's per-atom dump; contacts: its dump local (tags, forces)
        out[tag] = (read_last(wd / f"state.{tag}"), read_last_contacts(wd / f"contacts.{tag}", CONTACTS))
    out["geo"] = geo
    return out


def test_deck_is_dense_sheared_and_sliding(runs):
    state, contacts = runs["hertz.1"]
    assert runs["geo"]["n_atoms"] >= 500
    fn = np.linalg.norm(contacts.vector("force_normal"), axis=1)
    ft = np.linalg.norm(contacts.vector("force_tangential"), axis=1)
    at_limit = np.abs(ft - MU * fn) <= 1e-9 * fn
    assert len(contacts) > runs["geo"]["n_atoms"]        # dense: > 1 contact per grain
    assert at_limit.sum() >= 50, f"only {at_limit.sum()} sliding contacts"
    assert np.abs(state["vx"][state["type"] == 1]).max() > 0.05               # it moves


@pytest.mark.parametrize("tag", ["meltable.1", "meltable.2", "meltable.1.close", "meltable.2.close"])
def test_same_trajectories_as_stock(runs, tag):
    ref, _ = runs["hertz.1.close" if tag.endswith(".close") else "hertz.1"]
    got, _ = runs[tag]
    np.testing.assert_array_equal(ref["id"], got["id"])
    mean_d = 2 * ref["radius"][ref["type"] == 1].mean()
    dx = np.abs(ref.cols("x", "y", "z") - got.cols("x", "y", "z")).max()
    assert dx <= 1e-9 * mean_d, f"{tag}: largest position difference {dx:g} = {dx / mean_d:g} d"
    v_ref = ref.cols("vx", "vy", "vz")
    dv = np.abs(v_ref - got.cols("vx", "vy", "vz")).max()
    assert dv <= 1e-7 * np.abs(v_ref).max()


def test_same_contact_forces_as_stock(runs):
    ref = runs["hertz.1"][1]
    got = runs["meltable.1"][1]
    ref, got = ref.sorted_by_pair(), got.sorted_by_pair()
    pair = ("id_i", "id_j")
    np.testing.assert_array_equal(ref.cols(*pair), got.cols(*pair))
    forces = lambda c: np.hstack([c.vector("force_normal"), c.vector("force_tangential")])
    scale = np.abs(forces(ref)).max()
    assert np.abs(forces(ref) - forces(got)).max() <= 1e-9 * scale


def test_dry_specialisation_is_the_general_path_to_the_bit(runs):
    """contact_output yes sends every pair through the general compute_pair."""
    fast, _ = runs["meltable.1"]
    general, _ = runs["meltable.1.general"]
    np.testing.assert_array_equal(fast["id"], general["id"])
    for cols in (("x", "y", "z"), ("vx", "vy", "vz")):
        np.testing.assert_array_equal(fast.cols(*cols), general.cols(*cols))


def test_one_rank_is_stock_to_the_bit(runs):
    """On one rank the package does stock's Hertz and Mindlin arithmetic in stock's order
    (docs/architecture.md): positions, velocities, spins and contact forces equal stock's
    to the last bit (%.17g dumps), not only within the tolerance above."""
    ref, ref_contacts = runs["hertz.1"]
    got, got_contacts = runs["meltable.1"]
    for cols in (("x", "y", "z"), ("vx", "vy", "vz"), ("omegax", "omegay", "omegaz")):
        np.testing.assert_array_equal(ref.cols(*cols), got.cols(*cols))
    ref_contacts, got_contacts = ref_contacts.sorted_by_pair(), got_contacts.sorted_by_pair()
    for name in ("force_normal", "force_tangential"):
        np.testing.assert_array_equal(ref_contacts.vector(name), got_contacts.vector(name))


def test_close_pairs_matter(runs):
    """The close runs differ from the touching-only ones (contacts that open and close again
    within 1.2 (R_i + R_j) restart their spring from zero), so the comparison above sees how
    the package treats close pairs; and on one rank the package matches stock's close runs to
    the last bit, as without them."""
    plain, _ = runs["hertz.1"]
    close, close_contacts = runs["hertz.1.close"]
    dx = np.abs(plain.cols("x", "y", "z") - close.cols("x", "y", "z")).max()
    assert dx > 1e-6 * 2 * plain["radius"].mean(), f"close pairs change nothing ({dx:g})"
    got, got_contacts = runs["meltable.1.close"]
    for cols in (("x", "y", "z"), ("vx", "vy", "vz"), ("omegax", "omegay", "omegaz")):
        np.testing.assert_array_equal(close.cols(*cols), got.cols(*cols))
    # compute pair/gran/local lists the touching pairs only (stock adds a close pair only with a
    # force), the same ones with the same forces
    close_contacts, got_contacts = close_contacts.sorted_by_pair(), got_contacts.sorted_by_pair()
    np.testing.assert_array_equal(close_contacts.cols("id_i", "id_j"), got_contacts.cols("id_i", "id_j"))
    for name in ("force_normal", "force_tangential"):
        np.testing.assert_array_equal(close_contacts.vector(name), got_contacts.vector(name))
