"""Dissipation closure of the meltable contact (docs/model.md section 4: every joule
the contacts remove from mechanical energy becomes heat).

In the sheared shear cell, with a melt layer on a quarter of the gouge
grains (so friction, solid damping and melt viscosity all dissipate), the
summed per-grain dissipated power integrated over the run, plus the energy
the springs' stiffness changes freed (per-grain stiffnessPower: a ledger
item, not heat, docs/model.md 10.7), must equal the mechanical energy the
contacts removed:

    W_in - (KE_end - KE_start) - (U_end - U_start)

W_in: work of the top wall's grains on the gouge, integral of
-F_grains.v_wall (the bottom wall is frozen, so does no work); KE:
translational + rotational kinetic energy of the gouge; U: elastic energy
of the contacts, normal (Eq. 3 integrated: 2/5 E* sqrt(R*_s) delta_s^5/2)
plus tangential springs (k_t |xi|^2 / 2), computed here with numpy from the
dumped per-contact state and the grain radii.

Tolerance: the balance is exact only as dt -> 0 (the spring-energy change
of the overlap-dependent Mindlin stiffness is booked, so nothing is lost at
finite overlap).  What remains is first order in dt: the
Coulomb slip power from the spring cut-back is F v + k_t v^2 dt / 2, and the
once-per-step sampling of the power.  Measured here: 1.2 %, 0.6 %, 0.3 % at
dt = 5e-4, 2.5e-4, 1.25e-4.  So the test asks (a) 2 % at dt = 5e-4, (b) the
mismatch halves when dt halves (first order, ratio in [1.6, 2.5]), and (c)
the Richardson extrapolation to dt = 0 closes to 0.2 %.
"""
import pytest

from contact_energy import elastic_energy
from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_contacts
from meltable_post.drivers.packing import read_atoms
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck

DECK = REPO / "tests" / "decks" / "in.closure"
CONTACTS = deck_keywords(STOCK_SHEAR / "in.common")   # the compute of in.closure's dump local
D_MELT, TIME = 0.02, 1.0


def closure(dt):
    wd = workdir(f"closure.{dt:g}")
    geo, common = prepare_shear_cell(wd, seed=3)
    atoms = read_atoms(wd / "prepared.data")
    radius = {t: 0.5 * r[2] for t, r in atoms.items()}
    melt = {t: D_MELT for t, r in atoms.items() if r[1] == 1 and t % 4 == 0}
    (wd / "melt.in").write_text("".join(f"set atom {t} property/atom meltThickness {d!r}\n"
                                        for t, d in melt.items()))
    nshear = int(round(TIME / dt))
    blocks, _, _ = run_deck(DECK, 1, wd, dict(common, data="prepared.data", melt="melt.in",
                                              nshear=nshear, contacts="contacts",
                                              dt=dt), log="log.closure")
    th = blocks[-1]
    ke = th["ke_gouge"] + th["erot"]
    power, stiff, p_in = th["pdiss"], th["pstiff"], th["p_in"]
    # trapezoid over steps; the sample at step 0 is the setup pass (no heat), skip it
    w_in = dt * (0.5 * p_in[1] + p_in[2:-1].sum() + 0.5 * p_in[-1])
    heat = dt * (0.5 * power[1] + power[2:-1].sum() + 0.5 * power[-1])
    stiffness = dt * (0.5 * stiff[1] + stiff[2:-1].sum() + 0.5 * stiff[-1])
    c0, c1 = read_contacts(wd / "contacts", CONTACTS)
    grains = {t: (radius[t], melt.get(t, 0.0)) for t in radius}     # no melt/layer: D stays
    u0, u1 = elastic_energy(c0, grains), elastic_energy(c1, grains)
    removed = w_in - (ke[-1] - ke[1]) - (u1 - u0)
    melt_contacts = int((c1["melt_involved"] > 0).sum())
    return {"heat": heat, "stiffness": stiffness, "booked": heat + stiffness, "removed": removed, "w_in": w_in, "melt_contacts": melt_contacts,
            "dke": ke[-1] - ke[1], "du": u1 - u0}


@pytest.fixture(scope="module")
def results():
    return {dt: closure(dt) for dt in (5e-4, 2.5e-4)}


def test_heat_equals_removed_energy(results):
    r = results[5e-4]
    assert r["melt_contacts"] > 10            # melt viscosity takes part
    assert r["heat"] > 0.5 * r["w_in"] > 0    # most of the work becomes heat
    assert r["stiffness"] != 0.0              # the stiffness-change item is there
    assert r["booked"] == pytest.approx(r["removed"], rel=0.02), r


def test_mismatch_is_first_order_in_dt(results):
    err = {dt: (r["booked"] - r["removed"]) / r["booked"] for dt, r in results.items()}
    assert 1.6 <= err[5e-4] / err[2.5e-4] <= 2.5, err


def test_extrapolated_closure(results):
    r1, r2 = results[5e-4], results[2.5e-4]
    heat0 = 2 * r2["booked"] - r1["booked"]      # Richardson, first order
    removed0 = 2 * r2["removed"] - r1["removed"]
    assert heat0 == pytest.approx(removed0, rel=2e-3)
