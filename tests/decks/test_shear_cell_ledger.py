"""Energy ledger of the spring-driven shear cell with heat and wall loss
(docs/model.md sections 4 and 7):

    W_driver + W_load = d(KE_gouge + KE_wall) + dU_contacts + dU_spring
                        + E_dashpot + d(sensible + latent) + Q_lost + Q_walls + U_stiffness

W_driver, W_load, E_dashpot are fix wall/shear/spring outputs, Q_lost the
heat fix melt/layer removed through the wall sink (output 7; the wall's
output 13 is what it asked for, more where a face grain held less), the
heat content and Q_walls (heat of the wall contacts given to the wall grains,
outside the fix's group: none with edge_contact_heat inside, the default;
half with split) and U_stiffness (the springs' energy stiffness changes free,
output 18, docs/model.md 10.7) fix melt/layer's; KE_wall = M_w (v_x^2 + v_y^2)/2 with M_w the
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
import pytest

from shear_cell import DECK, cell_ledger, ledger_deck, prepare, run_cell, write_params

TIME = 15.0


def ledger(dt, edge="inside"):
    wd, geo = prepare(f"shear_cell_ledger.{dt:g}.{edge}")
    n = int(round(TIME / dt))
    p = write_params(wd / "params.in", {"kd": 2.0, "etad": 1.0, "theta_m": 1e6, "dt": dt,
                                        "edge_contact_heat": edge}, n, 1, n,
                     G=1.0, M=0.5, h_over_delta=0.1)
    deck = ledger_deck(DECK.read_text())
    (wd / "in.ledger").write_text(deck)
    # the compute must exist before the first run: it is defined before `run` above
    blocks, _, _ = run_cell(wd, 1, deck=wd / "in.ledger")
    out = cell_ledger(wd, geo, p, blocks[-1], 0, n)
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


def test_heat_never_negative(results):
    """Every heat term is >= 0 (docs/model.md 4.2): the stiffness change of the springs, which is
    negative while a contact loads, is a ledger item of its own (stiffnessPower, output 18), so no
    grain's generated power is negative and no grain cools below theta_0 (the sink is capped there)."""
    for r in results.values():
        assert r["stiffness_min"] < 0.0             # the loading contacts' term is there, and negative
        assert r["power_min"] >= 0.0
        assert r["temp_min"] >= r["theta0"] - 1e-12      # the sink's cap, to round-off


def test_ledger_closes(results):
    e1, e2 = results[5e-4]["mismatch"], results[2.5e-4]["mismatch"]
    assert abs(e1) < 0.03, results
    assert 1.6 <= e1 / e2 <= 2.5, (e1, e2)
    assert abs(2 * e2 - e1) < 0.003, (e1, e2)
