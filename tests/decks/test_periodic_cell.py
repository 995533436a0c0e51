"""The fully periodic shear cell: LIGGGHTS 3.8.0's triclinic box as the
package patches it (cmake/liggghts-fixes.cmake, fix 3), and
fix shear/periodic/spring (docs/fix_shear_periodic_spring.md), on a simple
cubic lattice of n^3 grains (tests/decks/in.periodic_lattice).

- The patched box: grains of diameter d > a on a lattice of spacing a touch
  their 6 neighbours, so the box holds 3 n^3 contacts, half of them between
  grains that touch through a periodic face (the unpatched box makes no
  ghost atoms and counts none of those).  Sheared by the stock fix deform
  through flips, the run keeps every atom and is the same on 1 and 2 ranks.
- The drive with no grain touching (tau = 0, a sparse lattice):
  M X'' = A K_D (v_D t - X) - A eta_D (X' - v_D), X(0) = X'(0) = 0, so
      X = v_D t - v_D/w_d exp(-g t/2) sin(w_d t),
  w_0^2 = A K_D/M, g = A eta_D/M, w_d^2 = w_0^2 - g^2/4; the box tilt is X
  folded into [-L/2, L/2] by flips.
- Stress control on touching grains (d = a = 1): the height settles where
  the Hertz force of one contact carries sigma on each unit cell, sigma =
  (4/3) Y* sqrt(R/2) delta^(3/2), Y* = E/(2 (1 - nu^2)), height n (1 - delta);
  the error decays as exp(-t B_cell/(B t_r)) with the column's modulus
  B_cell = d sigma/d(strain) = 1.5 sigma/delta.
- Restart continuity across box flips, bit for bit on 1 rank.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.periodic_lattice"
E, NU = 1.0e4, 0.3


def run(name, nranks=1, **variables):
    wd = workdir(f"periodic_cell/{name}.{nranks}")
    blocks, text, _ = run_deck(DECK, nranks, wd, variables, timeout=300)
    return blocks, text, wd


def nghost(text):
    return [float(l.split()[1]) for l in text.splitlines() if l.startswith("Nghost:")]


@pytest.fixture(scope="module")
def sheared():
    v = dict(n=8, a=1.0, d=1.05, erate=0.5, nsteps=4000, thermo_every=250)
    return {nr: run("deform", nr, **v) for nr in (1, 2)}


@pytest.mark.parametrize("nranks", [1, 2])
def test_patched_box_makes_ghosts_and_contacts(sheared, nranks):
    blocks, text, _ = sheared[nranks]
    (b,) = blocks
    assert nghost(text) and min(nghost(text)) > 0
    assert b["contacts"][0] == 3 * 8**3                 # every lattice bond, through the faces too
    assert np.all(b["Atoms"] == 8**3)
    assert np.min(b["tilt"]) < 0 < np.max(b["tilt"])    # flipped: erate 0.5 for 4 time units = 2 L
    assert np.all(np.abs(b["tilt"]) <= 0.5 * 8 + 1e-12)


def test_patched_box_same_on_1_and_2_ranks(sheared):
    one, two = sheared[1][0][0], sheared[2][0][0]
    for key in ("contacts", "tilt", "ke", "press[4]", "press[2]"):
        scale = max(1.0, float(np.max(np.abs(one[key]))))
        assert np.max(np.abs(one[key] - two[key])) < 1e-10 * scale, key


def test_drive_oscillator_closed_form():
    n, a, mass, kd, vd, etad, dt = 4, 3.0, 1.0, 0.01, 0.5, 0.001, 1e-3
    args = f"sigma 0 kd {kd} vd {vd} mass {mass} etad {etad} response 1 modulus 1"
    (b,), _, _ = run("oscillator", n=n, a=a, d=1.0, spring=1, drive_args=args, nsteps=20000,
                     thermo_every=500, dt=dt)
    area, L = (n * a) ** 2, n * a
    w0sq, g = area * kd / mass, area * etad / mass
    wd = math.sqrt(w0sq - g * g / 4)
    t = b["Step"] * dt
    x = vd * t - vd / wd * np.exp(-g * t / 2) * np.sin(wd * t)
    assert np.max(np.abs(b["X"] - x)) < 1e-5 * vd / wd
    assert np.allclose(b["xd"], vd * t, rtol=0, atol=1e-9)
    assert np.all(b["tau"] == 0) and np.all(b["gap"] == L)
    # the tilt is X folded by the flips, one per box length
    assert b["flips"][-1] == round(b["X"][-1] / L) >= 1
    assert np.allclose(b["tilt"] + b["flips"] * L, b["X"], rtol=0, atol=1e-9)


def test_stress_control_holds_sigma_yy():
    n, sigma, t_r, modulus, dt = 4, 10.0, 0.5, 1000.0, 1e-3
    args = f"sigma {sigma} kd 0.001 vd 0 mass 1 response {t_r} modulus {modulus}"
    (b,), _, _ = run("stress", n=n, a=1.0, d=1.0, spring=1, drive_args=args, nsteps=12000,
                     thermo_every=500, dt=dt)
    y_star = E / (2 * (1 - NU**2))
    delta = (sigma / (4 / 3 * y_star * math.sqrt(0.25))) ** (2 / 3)
    assert abs(b["height"][-1] - n * (1 - delta)) < 1e-7
    assert abs(b["syy"][-1] - sigma) < 1e-5 * sigma
    assert np.allclose(b["gap"], b["height"], rtol=0, atol=1e-12)
    # the error's decay rate against the servo's law for this column's modulus
    t, err = b["Step"] * dt, np.abs(b["height"] - n * (1 - delta))
    keep = (t > 1.0) & (err > 1e-9)
    rate = -np.polyfit(t[keep], np.log(err[keep]), 1)[0]
    expected = 1.5 * sigma / delta / (modulus * t_r)
    assert abs(rate / expected - 1) < 0.1


def test_restart_across_flips_is_continuous():
    args = "sigma 10 kd 20 vd 2 mass 5 response 0.5 modulus 1000"
    common = dict(n=4, a=1.0, d=1.02, spring=1, drive_args=args, nsteps=6000, thermo_every=250, out="rr")
    whole, _, wd = run("restart", restart_at=3000, **common)
    assert whole[1]["flips"][0] >= 1 and whole[1]["flips"][-1] > whole[1]["flips"][0]   # flips after it too
    from meltable_post.drivers.run import run_deck as again
    resumed, _, _ = again(DECK, 1, wd, dict(common, resume=1), log="log.resumed", timeout=300)
    (after,) = resumed
    for key in after:
        assert np.array_equal(after[key], whole[1][key]), key
