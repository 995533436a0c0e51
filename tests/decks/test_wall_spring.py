"""fix wall/shear/spring with no grain touching the wall (docs/model.md section 7):
a damped oscillator M x'' = -K_D A x - eta_D A x' (driver at rest), started
with velocity v0:

    x(t) = v0/w_d exp(-g t) sin(w_d t),  g = eta_D A/(2M),
    w_0^2 = K_D A / M,  w_d = sqrt(w_0^2 - g^2),  period 2 pi / w_d.

Velocity Verlet (dashpot implicit in the second half kick) is second order:
its phase error after time t is about w^3 dt^2 t / 24; with w dt = 5e-4 and
three periods that is 2e-7 of the amplitude, so the test asks 1e-6 for the
whole trajectory, the period (from zero crossings) and the decay per period.
Also: driver work is zero (v_D = 0) and the dashpot heat equals the lost
oscillator energy (to the same order).
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.outputs import WALL_SHEAR_SPRING
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.wall_spring"
WALL = WALL_SHEAR_SPRING.of("wall")  # the fix of in.wall_spring
NX, NZ, AREA = 10, 5, 50.0
MASS, KD, V0 = 2.0, 0.04, 0.01        # w0^2 = K A / M = 1
DT = 5e-4


def walls_only(path):
    g = [Grain(2, 1.0, 1.0, ix + 0.5, 0.5, iz + 0.5) for ix in range(NX) for iz in range(NZ)]
    g.append(Grain(1, 0.9, 1.0, 5.0, 3.0, 2.5))
    g += [Grain(3, 1.0, 1.0, ix + 0.5, 6.0, iz + 0.5) for ix in range(NX) for iz in range(NZ)]
    write_data(str(path), g, ((0, NX), (-0.5, 8.0), (0, NZ)), ntypes=3)


def run(etad, nranks=1, vd=0.0, nsteps=None):
    wd = workdir(f"wall_spring.{etad:g}.{vd:g}.{nranks}")
    walls_only(wd / "walls.data")
    (wd / "extra.in").write_text("")
    w0 = math.sqrt(KD * AREA / MASS)
    nsteps = nsteps or int(3 * 2 * math.pi / w0 / DT)
    blocks, _, _ = run_deck(DECK, nranks, wd, dict(data="walls.data", kd=KD, etad=etad, mass=MASS, vd=vd,
                                                   sigma=0.0, v0=V0, dt=DT, nsteps=nsteps, every=10,
                                                   extra="extra.in"))
    return blocks[-1]


def exact(t, etad):
    g = etad * AREA / (2 * MASS)
    wd = math.sqrt(KD * AREA / MASS - g * g)
    return V0 / wd * np.exp(-g * t) * np.sin(wd * t), g, wd


def zero_crossings(t, x):
    s = np.nonzero((x[:-1] > 0) & (x[1:] <= 0))[0]         # downward crossings
    return t[s] - x[s] * (t[s + 1] - t[s]) / (x[s + 1] - x[s])


@pytest.mark.parametrize("etad", [0.0, 0.002])
@pytest.mark.parametrize("nranks", [1, 2])
def test_damped_oscillation(etad, nranks):
    th = run(etad, nranks)
    t = th["Step"] * DT
    x = th[WALL("wall_x")]
    xe, g, wd = exact(t, etad)
    amp = V0 / wd
    assert np.abs(x - xe).max() <= 1e-6 * amp
    tc = zero_crossings(t, x)
    assert len(tc) >= 2
    period = np.diff(tc).mean()
    assert period == pytest.approx(2 * math.pi / wd, rel=1e-6)
    if etad > 0:
        # decay per period exp(-g T): from the velocity at the crossings
        # (there x = 0, v = v0 e^{-g t} * cos part = extreme of the envelope)
        k = np.searchsorted(t, tc)
        vx = th[WALL("wall_vx")]
        ratio = vx[k[1]] / vx[k[0]]
        assert ratio == pytest.approx(math.exp(-g * 2 * math.pi / wd), rel=1e-4)
        # energy: dashpot heat = initial KE - (KE + spring energy) now
        e_now = 0.5 * MASS * vx[-1] ** 2 + 0.5 * KD * AREA * x[-1] ** 2
        assert th[WALL("dashpot_heat")][-1] == pytest.approx(0.5 * MASS * V0**2 - e_now, rel=1e-5)
    assert np.abs(th[WALL("driver_work")]).max() == 0.0               # driver at rest does no work
