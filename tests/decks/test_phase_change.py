"""One grain fed a constant power P (per-atom heatSource), then drained by a
constant sink -P (docs/model.md section 5), against the closed forms:

heating   theta = theta_0 + P t / C                        until t1 = C dtheta_m / P
          theta = theta_m, V_m = P (t - t1) / (rho L_m)     until t2 = t1 + rho L_m V / P
          theta = theta_m + P (t - t2) / C                  (superheated melt)
cooling   the same backwards from the state at the end of heating.

C = m c_p; L_m defaults to c_p (theta_m - theta_0).  With a constant power
explicit Euler is exact, and the phase split within a step is exact, so
every phase must match to 1e-9 relative (the test uses 1e-10 of the scale).
The melt thickness is D = R - (R^3 - 3 V_m / 4 pi)^(1/3).  The fix's ledger
outputs: heat added/removed = P t, latent heat = rho L_m V_m.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.dump import read_dump
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.drivers.run import run_deck
from thermal import DECK as REPO_DECK, run_thermal

HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.thermal
R, RHO, CP, THETA0, THETA_M, P, DT = 0.5, 1.0, 2.0, 0.3, 1.3, 0.9, 1.0e-3
N1, N2 = 3600, 4400
EVERY = 40

V = 4 / 3 * math.pi * R**3
C = RHO * V * CP
RHO_L = RHO * CP * (THETA_M - THETA0)
T1 = C * (THETA_M - THETA0) / P
T2 = T1 + RHO_L * V / P


def heating(t):
    if t <= T1:
        return THETA0 + P * t / C, 0.0
    if t <= T2:
        return THETA_M, P * (t - T1) / RHO_L
    return THETA_M + P * (t - T2) / C, V


def cooling(t, theta_end):
    """state t after the sink starts, from the superheated state theta_end"""
    ta = C * (theta_end - THETA_M) / P
    tb = ta + RHO_L * V / P
    if t <= ta:
        return theta_end - P * t / C, V
    if t <= tb:
        return THETA_M, V - P * (t - ta) / RHO_L
    return THETA_M - P * (t - tb) / C, 0.0


def thickness(vm):
    return R - (R**3 - 3 * vm / (4 * math.pi)) ** (1 / 3) if vm > 0 else 0.0


@pytest.fixture(scope="module", params=[1, 2])
def result(request):
    wd = workdir(f"phase_change.{request.param}")
    blocks, dumps = run_thermal(
        wd, [Grain(1, 2 * R, RHO, 0.0, 0.0, 0.0)], request.param,
        [f"set atom 1 property/atom heatSource {P!r}"], box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)),
        stage2=f"set atom 1 property/atom heatSource {-P!r}\nrun {N2}",
        k=0.1, cp=CP, theta_m=THETA_M, theta0=THETA0, dt=DT, nsteps=N1, every=EVERY)
    return blocks, dumps


def test_schedule_crosses_every_phase():
    assert 0 < T1 < T2 < N1 * DT                 # heating reaches superheat
    theta_end = heating(N1 * DT)[0]
    assert C * (theta_end - THETA_M) / P + RHO_L * V / P < N2 * DT   # cooling gets below theta_m
    assert T1 / DT % 1 != 0                      # transitions fall inside a step


def test_heating_then_cooling(result):
    _, dumps = result
    theta_end = heating(N1 * DT)[0]
    seen = set()
    for a in dumps:
        step = a.step
        t = step * DT
        theta, vm = heating(t) if step <= N1 else cooling(t - N1 * DT, theta_end)
        assert a["f_Temp"][0] == pytest.approx(theta, rel=1e-10, abs=1e-10), step
        assert a["f_meltVolume"][0] == pytest.approx(vm, rel=1e-10, abs=1e-10 * V), step
        assert a["f_meltThickness"][0] == pytest.approx(thickness(vm), rel=1e-9, abs=1e-12), step
        if 0 < vm < V:
            assert a["f_Temp"][0] == THETA_M               # exactly at the melting point
            seen.add("melting" if step <= N1 else "freezing")
        elif vm == V:
            seen.add("superheat")
        else:
            seen.add("solid-cold" if theta < THETA0 else "solid")
    assert seen == {"solid", "melting", "superheat", "freezing", "solid-cold"}


def test_ledger(result):
    blocks, dumps = result
    heat_block, cool_block = blocks[-2], blocks[-1]
    t_end = N1 * DT
    assert heat_block[HEAT("heat_added")][-1] == pytest.approx(P * t_end, rel=1e-12)
    assert cool_block[HEAT("heat_removed")][-1] == pytest.approx(P * N2 * DT, rel=1e-12)
    # sensible + latent = initial + added - removed
    for b in (heat_block, cool_block):
        total = b[HEAT("sensible")] + b[HEAT("latent")]
        np.testing.assert_allclose(total, C * THETA0 + b[HEAT("heat_added")] - b[HEAT("heat_removed")], rtol=1e-12,
                                   atol=1e-12 * P * (N1 + N2) * DT)


def test_max_melt_depth_limits_the_melt_to_a_shell():
    """max_melt_depth f: only the shell of depth f R melts; then the grain
    superheats with D = f R (closed form with V replaced by the shell)."""
    f = 0.5
    v_shell = 4 / 3 * math.pi * (R**3 - ((1 - f) * R) ** 3)
    t2 = T1 + RHO_L * v_shell / P
    n = int(1.3 * t2 / DT)
    wd = workdir("phase_change.shell")
    deck = (REPO_DECK.read_text().replace("fix heat all melt/layer theta0 ${theta0}",
                                          "fix heat all melt/layer theta0 ${theta0} max_melt_depth 0.5"))
    (wd / "in.deck").write_text(deck)
    write_data(str(wd / "grains.data"), [Grain(1, 2 * R, RHO, 0.0, 0.0, 0.0)],
               ((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)), ntypes=1)
    (wd / "init.in").write_text(f"set atom 1 property/atom heatSource {P!r}\n")
    (wd / "props.in").write_text("")
    # a second run: its setup re-reads D of the fully molten shell (D = f R exactly)
    (wd / "stage2.in").write_text("set atom 1 property/atom heatSource 0.0\nrun 10\n")
    run_deck(wd / "in.deck", 1, wd, dict(data="grains.data", init="init.in", props="props.in", state="state",
                                         stage2="stage2.in", k=0.1, cp=CP, theta_m=THETA_M, theta0=THETA0,
                                         dt=DT, nsteps=n, every=EVERY))
    for a in read_dump(wd / "state"):
        step = a.step
        if step > n:
            continue
        t = step * DT
        if t <= T1:
            exp_theta, exp_vm = THETA0 + P * t / C, 0.0
        elif t <= t2:
            exp_theta, exp_vm = THETA_M, P * (t - T1) / RHO_L
        else:
            exp_theta, exp_vm = THETA_M + P * (t - t2) / C, v_shell
        assert a["f_Temp"][0] == pytest.approx(exp_theta, rel=1e-10, abs=1e-10), step
        assert a["f_meltVolume"][0] == pytest.approx(exp_vm, rel=1e-10, abs=1e-12), step
    assert a["f_meltThickness"][0] == pytest.approx(f * R, rel=1e-12)          # D = f R at the end
