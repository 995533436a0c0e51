"""Total energy ledger of a sheared, thermally insulated shear cell that
melts, re-freezes, bonds and breaks bonds (docs/model.md sections 3-6; fix
melt/layer on every grain, no boundary sink, bondStrength 1 % of E):

    W_driver = dKE + dU_elastic + d(sensible + latent) + U_melt + U_break + U_stiffness

Stage 1 shears under the normal load until grains melt at their contacts;
stage 2 holds the top wall still (no work) while conduction freezes the melt
and bonds form.  KE (gouge, translation + rotation) and the driver work come
from every-step thermo, U_elastic from the dumped contacts (Eq. 3 integrated,
the tangential springs and the bond springs, with each grain's melt
thickness), sensible and latent heat from the fix's outputs, and U_melt
(fix melt/layer output 16, melt_elastic_release) is the elastic energy of Eq. 3 that melt changes
free without work (the model does not make it heat; docs/fix_melt_layer.md),
U_break (output 17, break_elastic_release) the jump of Eq. 3's energy at bond breaks (the force
jumps to the Hertz law; negative for compressed bonds), U_stiffness (output
18, stiffness_elastic_release) the springs' energy that stiffness changes at
fixed extension free (docs/model.md 10.7, 10.8; not heat).  With broken_bond
frozen_reference the breaks keep the frozen overlap as reference: U_break is
0 and the ledger must close without it.

Two checks:
- exact: the heat content grows by exactly the heat the contacts generated
  (conduction moves heat, the phase split conserves it): 1e-10.
- the whole ledger closes to first order in dt (the known O(dt) errors are
  the dissipation closure's, test_dissipation_closure.py, and the once-per-
  step melt update).  Measured: -2.37 % at dt = 5e-4, -1.19 % at 2.5e-4
  (ratio 1.99), extrapolated to dt = 0: 0.01 %, with 585 and 719 bonds
  broken (U_break -0.23 and -0.26, U_melt 0.29 and 0.37, U_stiffness -0.035
  and -0.041, of a driver work of 3.76).  Without U_melt the mismatch stays at a few per cent of the work
  (proportional to the melt produced, whatever dt).  Required: 10 % at
  dt = 5e-4, a ratio of the two mismatches in [1.6, 2.5], and the
  Richardson extrapolation within 0.5 %.
- it melts and re-freezes: the melt fraction peaks during stage 1-2 and is
  lower at the end, bonds form and bonds break.
"""
import numpy as np
import pytest

from contact_energy import elastic_energy, melt_shell_energy
from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_contact_steps
from meltable_post.readers.dump import read_steps
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck

DECK = REPO / "tests" / "decks" / "in.ledger"
CONTACTS = deck_keywords(STOCK_SHEAR / "in.common")   # the compute of in.ledger's dump local
HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.ledger
TIME1, TIME2 = 1.5, 4.5
PARAMS = dict(cp=0.03, k=0.3, theta_m=1.0, latent=0.3, eta=0.05)


def grain_sizes(snap):
    """{id: (radius, melt thickness)} of a dump snapshot."""
    return {int(t): (r, d) for t, r, d in snap.cols("id", "radius", "f_meltThickness")}


def ledger(dt, nranks=1, keep=None, broken_bond="hertz", melt_modulus=0.0):
    wd = workdir(f"ledger.{dt:g}.{nranks}.{broken_bond}.{melt_modulus:g}")
    geo, common = prepare_shear_cell(wd, seed=3)
    n1, n2 = int(round(TIME1 / dt)), int(round(TIME2 / dt))
    blocks, _, _ = run_deck(DECK, nranks, wd, dict(common, data="prepared.data", nshear=n1, nrest=n2,
                                                   contacts="contacts", dt=dt,
                                                   pair_extra=f"contact_output yes broken_bond {broken_bond}",
                                                   melt_modulus=melt_modulus, **PARAMS),
                            log="log.ledger")
    s1, s2 = blocks[-2], blocks[-1]
    if keep is not None:
        keep["stage1"] = s1
    p = s1["p_in"]
    work = dt * (0.5 * p[1] + p[2:-1].sum() + 0.5 * p[-1])      # step 0 is the setup pass
    ke0 = s1["ke_gouge"][1] + s1["erot"][1]
    ke1 = s2["ke_gouge"][-1] + s2["erot"][-1]
    sensible, latent, generated = HEAT("sensible"), HEAT("latent"), HEAT("heat_generated")
    heat0 = s1[sensible][1] + s1[latent][1] - s1[generated][1]   # content before any generation
    heat1 = s2[sensible][-1] + s2[latent][-1]
    local = read_contact_steps(wd / "contacts", CONTACTS)
    atoms = read_steps(wd / "contacts.atoms")
    first, last = min(local), max(local)
    assert last == n1 + n2
    u0 = elastic_energy(local[first], grain_sizes(atoms[first]), melt_modulus)
    u1 = elastic_energy(local[last], grain_sizes(atoms[last]), melt_modulus)
    melt = np.concatenate([s1[HEAT("melt_fraction")], s2[HEAT("melt_fraction")]])
    shells = max(melt_shell_energy(local[s], grain_sizes(atoms[s]), melt_modulus) for s in local)
    return {"work": work, "dke": ke1 - ke0, "du": u1 - u0, "dheat": heat1 - heat0,
            "generated": s2[generated][-1], "heat_content": heat1, "melt": melt,
            "bonds_formed": s2[HEAT("bonds_formed")][-1], "bonds": s2[HEAT("bonds")][-1],
            "bonds_broken": s2[HEAT("bonds_broken_tension")][-1] + s2[HEAT("bonds_broken_shear")][-1],
            "melt_release": s2[HEAT("melt_elastic_release")][-1],
            "break_release": s2[HEAT("break_elastic_release")][-1],
            "stiffness_release": s2[HEAT("stiffness_elastic_release")][-1], "shell_energy_max": shells}


@pytest.fixture(scope="module")
def results():
    return {dt: ledger(dt) for dt in (5e-4, 2.5e-4)}


@pytest.fixture(scope="module")
def frozen():
    """The same cell with broken_bond frozen_reference (docs/model.md section 10.10)."""
    return {dt: ledger(dt, broken_bond="frozen_reference") for dt in (5e-4, 2.5e-4)}


def mismatch(r):
    return (r["work"] - r["dke"] - r["du"] - r["dheat"] - r["melt_release"] - r["break_release"]
            - r["stiffness_release"]) / r["work"]


def test_melts_and_refreezes(results):
    r = results[5e-4]
    peak = r["melt"].max()
    assert peak > 1e-3                                   # grains melted
    assert r["melt"][-1] < 0.8 * peak                    # and the melt froze back
    assert r["bonds_formed"] > 10 and r["bonds"] > 0     # welding by solidification
    assert r["bonds_broken"] > 10                         # and breaking


def test_heat_content_equals_heat_generated(results):
    for r in results.values():
        assert r["dheat"] == pytest.approx(r["generated"], rel=1e-10)


def test_ledger_closes(results):
    err = {dt: mismatch(r) for dt, r in results.items()}
    assert abs(err[5e-4]) < 0.10, err
    assert 1.6 <= err[5e-4] / err[2.5e-4] <= 2.5, err
    extrapolated = 2 * err[2.5e-4] - err[5e-4]
    assert abs(extrapolated) < 0.005, err


def test_frozen_reference_breaks_inject_nothing(results, frozen):
    """With the frozen reference a break changes no force in compression and
    frees its tension as heat: output 17 stays 0, the heat content still
    equals the heat generated, and the ledger closes as with the Hertz rule."""
    for r in frozen.values():
        assert r["bonds_broken"] > 10
        assert r["break_release"] == 0.0
        assert r["dheat"] == pytest.approx(r["generated"], rel=1e-10)
    err = {dt: mismatch(r) for dt, r in frozen.items()}
    assert abs(err[5e-4]) < 0.10, err
    assert abs(2 * err[2.5e-4] - err[5e-4]) < 0.005, err
    assert results[5e-4]["break_release"] < 0.0               # the Hertz rule injects energy


def test_same_on_two_ranks(results):
    """Stage 1 (melt onset included) on 2 ranks: the same heat, melt and
    kinetic energy series to 1e-9 before chaos can amplify round-off."""
    one, two = {}, {}
    r1, r2 = ledger(5e-4, 1, keep=one), ledger(5e-4, 2, keep=two)
    a, b = one["stage1"], two["stage1"]
    assert (a[HEAT("melt_fraction")] > 0).any()          # melting happens in stage 1
    for col in (HEAT("melt_fraction"), HEAT("latent"), HEAT("heat_generated"), "ke_gouge", "p_in"):
        scale = np.abs(a[col]).max()
        assert np.abs(a[col] - b[col]).max() <= 1e-9 * scale, col
    assert mismatch(r2) == pytest.approx(mismatch(r1), abs=1e-3)


@pytest.fixture(scope="module")
def shells():
    """The same cell with melt that keeps its volume: meltModulus 0.01 E
    (docs/model.md 3.7), the shells' energy in the oracle's U_elastic."""
    return {dt: ledger(dt, melt_modulus=100.0) for dt in (5e-4, 2.5e-4)}


def test_ledger_closes_with_melt_shells(results, shells):
    """The shells' force is elastic (U_m continuous, output 16 books its
    change under melt changes): the heat content still equals the heat
    generated and the ledger closes to first order in dt as without them,
    while the shells carry load: their energy reaches 0.1 % of the driver
    work.  Measured at dt = 5e-4: output 16 is 0.35 with the shells, 0.29
    without, of a work of 3.76; a shell release left out of it would stay
    in the extrapolation to dt = 0."""
    for r in shells.values():
        assert r["dheat"] == pytest.approx(r["generated"], rel=1e-10)
    err = {dt: mismatch(r) for dt, r in shells.items()}
    assert abs(err[5e-4]) < 0.10, err
    assert abs(2 * err[2.5e-4] - err[5e-4]) < 0.005, err
    assert shells[5e-4]["shell_energy_max"] > 1e-3 * shells[5e-4]["work"]
    assert results[5e-4]["shell_energy_max"] == 0.0
