"""fix melt/layer `every N` (thermal sub-cycling): the heat of N steps is
gathered per grain (heatPending, heatSinkPending) and integrated on every
N-th step (docs/fix_melt_layer.md "Heat every N steps").

Oracles, independent of the code:
- constant power (one grain heated by P, then drained by -P, through every
  phase): explicit Euler is exact for a constant power, so on every heat
  step the state is the closed form of test_phase_change at that step, and
  between heat steps it is the closed form at the last heat step; the
  pending heat is P dt (steps since).  Exact to 1e-10 of the scale; the
  ledger closes with the pending heat (output 19) at every output step.
- conduction of two fixed grains: the temperature difference of the
  scheme is (1 - N dt/tau)^(n/N), to 1e-9; its distance from the exact
  exp(-t/tau) is the Euler error (t/tau)(N dt/tau)/2 = 1e-4 at N dt =
  1e-3 tau, 400 times that of N = 1 (so the test sees whether N acts).
- the bonding, melting shear cell (in.restart_setup, 3,250 steps): N = 5
  against N = 1, melt fraction, mean temperature, heat generated and bonds
  formed within the tolerances below (measured differences: see the test),
  and the heat ledger closed exactly with the pending heat.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.packing import Grain
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import prepare_shear_cell, run_deck
from thermal import run_thermal

import test_phase_change as pc

HEAT = MELT_LAYER.of("heat")
HERE = REPO / "tests" / "decks"
EVERY_PC = 6          # dumps every pc.EVERY = 40 steps: mostly between heat steps


@pytest.fixture(scope="module")
def phase_change():
    wd = workdir("heat_every.phase_change")
    P = pc.P
    blocks, dumps = run_thermal(
        wd, [Grain(1, 2 * pc.R, pc.RHO, 0.0, 0.0, 0.0)], 1,
        [f"set atom 1 property/atom heatSource {P!r}"], box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)),
        stage2=f"set atom 1 property/atom heatSource {-P!r}\nrun {pc.N2}",
        k=0.1, cp=pc.CP, theta_m=pc.THETA_M, theta0=pc.THETA0, dt=pc.DT, nsteps=pc.N1, every=pc.EVERY,
        melt_extra=f"every {EVERY_PC}")
    return blocks, dumps


def test_constant_power_state_is_the_closed_form_at_the_last_heat_step(phase_change):
    _, dumps = phase_change
    assert pc.N1 % EVERY_PC == 0                       # the sink starts on a heat step
    theta_end = pc.heating(pc.N1 * pc.DT)[0]
    between = 0
    for a in dumps:
        last = a.step // EVERY_PC * EVERY_PC
        between += last != a.step
        t = last * pc.DT
        theta, vm = pc.heating(t) if last <= pc.N1 else pc.cooling(t - pc.N1 * pc.DT, theta_end)
        assert a["f_Temp"][0] == pytest.approx(theta, rel=1e-10, abs=1e-10), a.step
        assert a["f_meltVolume"][0] == pytest.approx(vm, rel=1e-10, abs=1e-10 * pc.V), a.step
    assert between > len(dumps) // 2


def test_pending_heat_and_ledger(phase_change):
    blocks, _ = phase_change
    for b, sign in ((blocks[-2], 1.0), (blocks[-1], -1.0)):
        steps = np.asarray(b["Step"]).astype(int)
        pending = b[HEAT("heat_pending")]
        np.testing.assert_allclose(pending, sign * pc.P * pc.DT * (steps % EVERY_PC), rtol=1e-9, atol=1e-14)
        total = b[HEAT("sensible")] + b[HEAT("latent")] + pending
        np.testing.assert_allclose(total, pc.C * pc.THETA0 + b[HEAT("heat_added")] - b[HEAT("heat_removed")],
                                   rtol=1e-12, atol=1e-12 * pc.P * (pc.N1 + pc.N2) * pc.DT)
    assert (blocks[-2][HEAT("heat_pending")] != 0).any()


def test_conduction_follows_the_sub_cycled_scheme():
    import test_heat_conduction as hc
    R1, R2, DELTA, RHO, K, CP = hc.R1, hc.R2, hc.DELTA, hc.RHO, hc.K, hc.CP
    grains = [Grain(1, 2 * R1, RHO, -(R1 - DELTA / 2), 0, 0), Grain(1, 2 * R2, RHO, R2 - DELTA / 2, 0, 0)]
    m1, m2 = (4 / 3 * math.pi * R**3 * RHO for R in (R1, R2))
    a = math.sqrt(R1 * R2 / (R1 + R2) * DELTA)
    tau = 1 / (2 * a * K * (1 / (m1 * CP) + 1 / (m2 * CP)))
    dt, n_every, nsteps = 2.5e-6 * tau, 400, 80000
    wd = workdir("heat_every.conduction")
    _, dumps = run_thermal(wd, grains, 1, ["set atom 1 property/atom Temp 1.0", "set atom 2 property/atom Temp 0.0"],
                           box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)), k=K, cp=CP, theta_m=10.0, theta0=0.0,
                           dt=dt, nsteps=nsteps, every=8000, melt_extra=f"every {n_every}")
    assert len(dumps) == 11
    x = n_every * dt / tau
    for d in dumps:
        diff = d["f_Temp"][0] - d["f_Temp"][1]
        assert diff == pytest.approx((1 - x) ** (d.step // n_every), rel=1e-9), d.step
        t = d.step * dt / tau
        if d.step:
            err = diff / math.exp(-t) - 1
            assert -1.5 * t * x / 2 < err < -0.5 * t * x / 2, (d.step, err)


def cell(prepared, every):
    wd = workdir(f"heat_every.cell.{every}")
    blocks, _, _ = run_deck(HERE / "in.restart_write", 1, wd,
                            {"deckdir": HERE, "data": prepared, "n1": 3000, "n2": 250, "restart": "r.restart",
                             "state": "state", "melt_extra": f"every {every}"}, log="log.A")
    return blocks


def test_sheared_melting_cell_agrees_with_every_step(tmp_path_factory):
    """N = 5 against N = 1 on the bonding, melting cell of the restart tests
    (3,250 steps, melt from step ~1,750).  Before the first melt heat does not
    act on the grains, so the heat generated is the same to round-off; after
    it the runs part.  Allowed at the end: mean temperature and heat generated
    within 1 % (measured 0.30 % and 0.43 %), melt fraction within 25 %
    (measured 3.6 %; the melt is a few grains' thin layers) and bonds present
    within 30 % (34 and 27).  Bonds formed is not compared: with N = 1 the
    melt front flickers, a contact at theta_m forming and melting its bond
    step after step (2,303 formations for 34 bonds), which N = 5 averages out
    (706)."""
    wd = workdir("heat_every.cell.prepare")
    prepare_shear_cell(wd, seed=3)
    one, five = cell(wd / "prepared.data", 1), cell(wd / "prepared.data", 5)
    a, b = one[0], five[0]
    before = np.asarray(a[HEAT("melt_fraction")]) == 0
    assert before.sum() >= 3 and not before[-1]
    np.testing.assert_allclose(np.asarray(b[HEAT("heat_generated")])[before],
                               np.asarray(a[HEAT("heat_generated")])[before], rtol=1e-12)
    end1, end5 = one[-1], five[-1]
    for name, rtol in (("mean_temp", 0.01), ("heat_generated", 0.01), ("melt_fraction", 0.25), ("bonds", 0.3)):
        assert end5[HEAT(name)][-1] == pytest.approx(end1[HEAT(name)][-1], rel=rtol), name
    assert end1[HEAT("melt_fraction")][-1] > 0 and end1[HEAT("bonds")][-1] > 0
