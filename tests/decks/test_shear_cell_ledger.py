"""Energy ledger of the spring-driven shear cell with heat and wall loss
(docs/model.md sections 4 and 7):

    W_driver + W_load = d(KE_gouge + KE_wall) + dU_contacts + dU_spring
                        + E_dashpot + d(sensible + latent) + Q_lost + Q_walls

W_driver, W_load, E_dashpot are fix wall/shear/spring outputs, Q_lost the
heat fix melt/layer removed through the wall sink (output 7; the wall's
output 13 is what it asked for, more where a face grain held less), the
heat content and Q_walls (heat of the wall contacts given to the wall grains,
outside the fix's group: none with edge_contact_heat inside, the default;
half with split) fix melt/layer's; KE_wall = M_w (v_x^2 + v_y^2)/2 with M_w the
summed mass of the wall grains, U_spring = A K_D (x_D - x_w)^2 / 2, and
U_contacts from the dumped contacts (as in test_energy_ledger).  The balance
is exact only as dt -> 0 (the errors of test_dissipation_closure).  Measured:
-1.9 % of the driver work at dt = 5e-4, -0.96 % at 2.5e-4 (first order),
-0.015 % extrapolated to dt = 0.  Required: below 3 % at dt = 5e-4, a ratio of
the two mismatches in [1.6, 2.5], and the Richardson extrapolation within
0.3 %.  The heat content must equal heat generated minus heat lost to
1e-10.  Without melting, heat does not act on the grains, so the two
edge_contact_heat rules give the same trajectory: the heat the split rule
puts into the wall grains is exactly what the inside rule adds to the gouge.
"""
import math

import pytest

from contact_energy import elastic_energy
from meltable_post.contacts import deck_keywords, read_contact_steps
from meltable_post.dump import read_steps
from meltable_post.packing import read_atoms
from shear_cell import DECK, HEAT, WALL, prepare, run_cell, write_params
from test_energy_ledger import grain_sizes

TIME = 15.0


def ledger(dt, edge="inside"):
    wd, geo = prepare(f"shear_cell_ledger.{dt:g}.{edge}")
    n = int(round(TIME / dt))
    p = write_params(wd / "params.in", {"kd": 2.0, "etad": 1.0, "theta_m": 1e6, "dt": dt,
                                        "edge_contact_heat": edge}, n, 1, n,
                     G=1.0, M=0.5, h_over_delta=0.1)
    deck = (DECK.read_text()
            .replace("compute ke_gouge gouge ke",
                     "compute ke_gouge gouge ke\ncompute erot gouge erotate/sphere\n"
                     "compute contacts all pair/gran/local id force_normal force_tangential history\n"
                     "dump contacts all local ${nsteps} cell.contacts c_contacts[1] c_contacts[2] "
                     "c_contacts[10] c_contacts[11] c_contacts[12] c_contacts[13] c_contacts[14] "
                     "c_contacts[15] c_contacts[16] c_contacts[17]\n"
                     "dump_modify contacts format \"%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n"
                     "dump melt all custom ${nsteps} cell.contacts.atoms id radius f_meltThickness\n"
                     "dump_modify melt sort id format \"%d %.17g %.17g\"")
            .replace(f"c_ke_gouge {WALL.ref('driver_work')}",
                     f"c_ke_gouge c_erot {WALL.refs('dashpot_heat', 'load_work', 'wall_vy')} "
                     f"{HEAT.refs('heat_outside', 'heat_removed')} {WALL.ref('driver_work')}")
            )
    (wd / "in.ledger").write_text(deck)
    # the compute must exist before the first run: it is defined before `run` above
    blocks, _, _ = run_cell(wd, 1, deck=wd / "in.ledger")
    th = blocks[-1]
    atoms = read_atoms(wd / "prepared.data")
    m_wall = sum(r[3] * math.pi / 6 * r[2] ** 3 for r in atoms.values() if r[1] == 3)
    area = geo["area"]

    def mech(k):
        ke = th["ke_gouge"][k] + th["erot"][k]
        ke_wall = 0.5 * m_wall * (th[WALL("wall_vx")][k] ** 2 + th[WALL("wall_vy")][k] ** 2)
        spring = 0.5 * area * p["kd"] * (th[WALL("driver_x")][k] - th[WALL("wall_x")][k]) ** 2
        return ke + ke_wall + spring

    local = read_contact_steps(wd / "cell.contacts", deck_keywords(wd / "in.ledger"))
    melt = read_steps(wd / "cell.contacts.atoms")
    du = (elastic_energy(local[n], grain_sizes(melt[n]))
          - elastic_energy(local[0], grain_sizes(melt[0])))
    driver_work, load_work = th[WALL("driver_work")], th[WALL("load_work")]
    work = driver_work[-1] + load_work[-1] - load_work[0]
    heat = th[HEAT("latent")] + th[HEAT("sensible")]
    out = {"work": work, "dmech": mech(-1) - mech(0), "du": du, "dash": th[WALL("dashpot_heat")][-1],
           "dheat": heat[-1] - heat[0], "lost": th[HEAT("heat_removed")][-1],
           "requested": th[WALL("heat_lost")][-1],
           "generated": th[HEAT("heat_generated")][-1], "walls": th[HEAT("heat_outside")][-1]}
    out["mismatch"] = (out["work"] - out["dmech"] - out["du"] - out["dash"] - out["dheat"] - out["lost"]
                       - out["walls"]) \
        / driver_work[-1]
    return out


@pytest.fixture(scope="module")
def results():
    out = {dt: ledger(dt) for dt in (5e-4, 2.5e-4)}
    out["split"] = ledger(5e-4, edge="split")
    return out


def test_heat_content_bookkeeping(results):
    for r in results.values():
        assert r["lost"] > 0 and r["generated"] > 0
        assert r["dheat"] == pytest.approx(r["generated"] - r["lost"], rel=1e-10, abs=1e-12)
        # the sink never takes more than the wall asks (less where a face grain would go below theta_0)
        assert r["lost"] <= r["requested"] * (1 + 1e-12)


def test_wall_contact_heat_goes_to_the_gouge(results):
    inside, split = results[5e-4], results["split"]
    assert inside["walls"] == 0.0
    assert split["walls"] > 0.01 * split["generated"]          # the split rule loses a visible share
    assert inside["work"] == pytest.approx(split["work"], rel=1e-12)   # same trajectory
    assert inside["generated"] == pytest.approx(split["generated"] + split["walls"], rel=1e-9)
    assert abs(split["mismatch"]) < 0.03                        # its ledger closes with Q_walls


def test_ledger_closes(results):
    e1, e2 = results[5e-4]["mismatch"], results[2.5e-4]["mismatch"]
    assert abs(e1) < 0.03, results
    assert 1.6 <= e1 / e2 <= 2.5, (e1, e2)
    assert abs(2 * e2 - e1) < 0.003, (e1, e2)
