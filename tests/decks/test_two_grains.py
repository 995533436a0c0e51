"""Two-grain decks for the meltable contact (docs/model.md sections 2-3), each pair
isolated, checked against closed forms written out here with numpy:

- head-on pairs at rest with set melt thicknesses: the normal force is Eq. 3
  on the solid cores, F = E* sqrt(R*_s) delta_s^(3/2), and zero once the solid
  cores separate (delta_s <= 0) even though the melt layers still touch;
- a melt-involved pair sliding: no Coulomb force, no spring; the tangential
  force is exactly the viscous -zeta v_t with zeta = 6 pi eta R*;
- a dry pair sliding the same way (control): spring k_t v_t dt plus the
  tangential dashpot, as stock LIGGGHTS;
- the dissipated power, half to each grain: zeta v_t^2 or gamma_t v_t^2.

Every pair straddles the rank boundary on 2 ranks (pair computed on both
ranks), so 1 and 2 ranks must give the same numbers.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_last_contacts
from meltable_post.readers.dump import read_last
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.pairs"
CONTACTS = deck_keywords(DECK)       # compute pair/gran/local of in.pairs
E, NU, REST, MU, ETA, DT, RHO = 1.0e4, 0.3, 0.5, 0.5, 0.7, 1.0e-4, 1.0

# (R1, R2, D1, D2, delta, v_t of grain 2 along y)
PAIRS = [
    (0.5, 0.5, 0.0, 0.0, 0.010, 0.0),     # Hertz
    (0.5, 0.4, 0.02, 0.0, 0.030, 0.0),    # melt on one grain, delta_s = 0.01
    (0.5, 0.45, 0.01, 0.015, 0.035, 0.0), # melt on both, delta_s = 0.01
    (0.4, 0.6, 0.01, 0.01, 0.025, 0.0),   # unequal radii
    (0.5, 0.5, 0.02, 0.02, 0.030, 0.0),   # delta_s = -0.01: melt touches, cores apart
    (0.5, 0.5, 0.01, 0.0, 0.020, 1.0),    # melt-involved, sliding
    (0.5, 0.5, 0.0, 0.0, 0.010, 0.3),     # dry, sliding (control)
    (0.5, 0.5, 0.02, 0.02, 0.030, 0.3),   # melt only, sliding
]
SPACING = 3.0

yeff = E / (2 * (1 - NU**2))
e_star = 4.0 / 3.0 * yeff                      # Eq. 4
geff = E / (4 * (2 - NU) * (1 + NU))
beta = math.log(REST) / math.sqrt(math.log(REST) ** 2 + math.pi**2)


def expected(R1, R2, D1, D2, delta, vt):
    """Force on grain 1 (x, y), torque z on grain 1, power per grain."""
    ds = delta - D1 - D2
    rs = (R1 - D1) * (R2 - D2) / (R1 + R2 - D1 - D2)
    fn = e_star * math.sqrt(rs) * ds**1.5 if ds > 0 else 0.0   # Eq. 3, no bond
    fy, power = 0.0, 0.0
    if vt:
        reff = R1 * R2 / (R1 + R2)
        if D1 + D2 > 0:                                        # viscous only
            zeta = 6 * math.pi * ETA * reff
            fy, power = zeta * vt, zeta * vt**2
        else:                                                  # Mindlin + dashpot
            a = math.sqrt(reff * delta)
            m1, m2 = (4 / 3 * math.pi * R**3 * RHO for R in (R1, R2))
            kt = 8 * geff * a
            gammat = -2 * math.sqrt(5 / 6) * beta * math.sqrt(kt * m1 * m2 / (m1 + m2))
            fy, power = kt * vt * DT + gammat * vt, gammat * vt**2
            assert fy < MU * fn                               # sticking
    cri = R1 - 0.5 * delta
    return -fn, fy, cri * fy, 0.5 * power


def write_pairs(wd, temps=None):
    """Data file and set commands for PAIRS; temps: (theta_1, theta_2) per pair."""
    grains, vel, melt = [], [], []
    for k, (R1, R2, D1, D2, delta, vt) in enumerate(PAIRS):
        z = k * SPACING
        grains.append(Grain(1, 2 * R1, RHO, -(R1 - 0.5 * delta), 0.0, z))
        grains.append(Grain(1, 2 * R2, RHO, +(R2 - 0.5 * delta), 0.0, z))
        vel += [(0, 0, 0, 0, 0, 0), (0, vt, 0, 0, 0, 0)]
        melt += [(2 * k + 1, D1), (2 * k + 2, D2)]
    box = ((-1.5, 1.5), (-1.5, 1.5), (-1.5, SPACING * len(PAIRS)))
    write_data(str(wd / "pairs.data"), grains, box, ntypes=1, velocities=vel)
    lines = [f"set atom {i} property/atom meltThickness {d!r}\n" for i, d in melt]
    if temps:
        lines += [f"set atom {2 * k + 1 + m} property/atom Temp {t[m]!r}\n"
                  for k, t in enumerate(temps) for m in (0, 1)]
    (wd / "melt.in").write_text("".join(lines))


@pytest.fixture(scope="module", params=[1, 2])
def run(request):
    n = request.param
    wd = workdir(f"two_grains.{n}")
    write_pairs(wd)
    (wd / "extra.in").write_text("")
    run_deck(DECK, n, wd, {"data": "pairs.data", "melt": "melt.in", "state": "state", "eta": ETA,
                           "contacts": "contacts", "extra": "extra.in"})
    return read_last(wd / "state"), read_last_contacts(wd / "contacts", CONTACTS)


@pytest.fixture(scope="module")
def state(run):
    return run[0]


@pytest.mark.parametrize("k", range(len(PAIRS)))
def test_pair(state, k):
    fx, fy, tz, p = expected(*PAIRS[k])
    g1, g2 = 2 * k, 2 * k + 1                                  # rows (sorted by id)
    f, tqz = state.cols("fx", "fy", "fz"), state["tqz"]
    power, melt = state["f_dissipatedPower"], state["f_meltThickness"]
    tol = 1e-12 * max(1.0, abs(fx), abs(fy))
    assert f[g1, 0] == pytest.approx(fx, abs=tol, rel=1e-12)   # normal, Eq. 3
    assert f[g1, 1] == pytest.approx(fy, abs=tol, rel=1e-12)   # tangential
    assert abs(f[g1, 2]) <= tol                                # nothing out of plane
    assert tqz[g1] == pytest.approx(tz, abs=tol, rel=1e-12)    # torque on grain 1
    np.testing.assert_allclose(f[g2], -f[g1], rtol=0, atol=tol)  # Newton 3
    assert power[g1] == pytest.approx(p, abs=1e-14, rel=1e-12)  # half the power each
    assert power[g2] == pytest.approx(p, abs=1e-14, rel=1e-12)
    assert melt[g1] == PAIRS[k][2] and melt[g2] == PAIRS[k][3]  # melt thickness as set


def test_melt_pair_has_no_coulomb_force(state):
    # the sliding melt pair: its tangential force exceeds mu*Fn, i.e. it is
    # not Coulomb-limited, and equals the viscous force only
    k = 5
    fx, fy, _, _ = expected(*PAIRS[k])
    assert abs(fy) > MU * abs(fx)
    assert state["fy"][2 * k] == pytest.approx(fy, rel=1e-12)


def test_per_contact_output(run):
    """compute pair/gran/local history: contact radius a = sqrt(R* delta),
    delta_s, the melt-involved flag and the contact's dissipated power."""
    _, c = run
    touching = [k for k in range(len(PAIRS))]
    assert len(c) == len(touching)                       # one row per contact
    for id_i, id_j, delta_b, radius, delta_s, melt, power in c.cols(
            "id_i", "id_j", "delta_b", "contact_radius", "delta_s", "melt_involved", "dissipated_power"):
        k = int(min(id_i, id_j) - 1) // 2
        R1, R2, D1, D2, delta, vt = PAIRS[k]
        assert {int(id_i), int(id_j)} == {2 * k + 1, 2 * k + 2}
        assert delta_b == 0.0                                        # no bond
        assert radius == pytest.approx(math.sqrt(R1 * R2 / (R1 + R2) * delta), rel=1e-12)
        assert delta_s == pytest.approx(delta - D1 - D2, rel=1e-9, abs=1e-15)
        assert melt == (1.0 if D1 + D2 > 0 else 0.0)
        assert power == pytest.approx(2 * expected(*PAIRS[k])[3], rel=1e-12, abs=1e-15)


def test_arrhenius_viscosity():
    """viscosity arrhenius: eta(theta) = eta_ref exp[T_a (1/theta - 1/theta_ref)]
    per molten grain, the contact taking the mean over its molten grains
    (pair 5: grain 1 only; pair 7: both)."""
    t_a, theta_ref = 5.0, 2.0
    temps = [(1.0 + 0.1 * k, 3.0 - 0.2 * k) for k in range(len(PAIRS))]
    wd = workdir("two_grains.arrhenius")
    write_pairs(wd, temps)
    (wd / "extra.in").write_text(
        f"fix m7 all property/global meltViscosityActivationTemperature peratomtype {t_a}\n"
        f"fix m8 all property/global meltViscosityReferenceTemperature peratomtype {theta_ref}\n"
        "fix Temp all property/atom Temp scalar yes yes no 1.0\n")
    run_deck(DECK, 1, wd, {"data": "pairs.data", "melt": "melt.in", "state": "state", "eta": ETA,
                           "contacts": "contacts", "extra": "extra.in", "law": "arrhenius"})
    st = read_last(wd / "state")
    for k in (5, 7):                                   # the melt pairs that slide
        R1, R2, D1, D2, delta, vt = PAIRS[k]
        molten = [t for t, D in zip(temps[k], (D1, D2)) if D > 0]   # the melt's own temperatures
        eta = np.mean([ETA * math.exp(t_a * (1 / t - 1 / theta_ref)) for t in molten])
        zeta = 6 * math.pi * eta * R1 * R2 / (R1 + R2)
        assert st["fy"][2 * k] == pytest.approx(zeta * vt, rel=1e-12)
        assert st["fy"][2 * k] != pytest.approx(6 * math.pi * ETA * R1 * R2 / (R1 + R2) * vt, rel=1e-3)


@pytest.mark.parametrize("n", [1, 2])
def test_melt_shells_carry_a_normal_load(n):
    """meltModulus E_m (docs/model.md 3.7): a pair whose shells overlap
    and whose cores do not (0 < delta <= D_1 + D_2: pairs 4 and 7) adds
    F_m = E_m sqrt(R* delta) delta, R* of the whole grains, to Eq. 3; every
    other pair is unchanged, and so are the tangential forces and the heat
    (the shells store energy, they dissipate none)."""
    e_melt = 55.0
    wd = workdir(f"two_grains.melt_shells.{n}")
    write_pairs(wd)
    (wd / "extra.in").write_text(f"fix m9 all property/global meltModulus peratomtype {e_melt!r}\n")
    run_deck(DECK, n, wd, {"data": "pairs.data", "melt": "melt.in", "state": "state", "eta": ETA,
                           "contacts": "contacts", "extra": "extra.in"})
    st = read_last(wd / "state")
    f = st.cols("fx", "fy")
    for k, (R1, R2, D1, D2, delta, vt) in enumerate(PAIRS):
        fx, fy, _, p = expected(R1, R2, D1, D2, delta, vt)
        if 0 < delta <= D1 + D2:                                     # cores apart: the shells carry it
            fx -= e_melt * math.sqrt(R1 * R2 / (R1 + R2) * delta) * delta   # on grain 1, pushed to -x
        tol = 1e-12 * max(1.0, abs(fx))
        assert f[2 * k, 0] == pytest.approx(fx, abs=tol, rel=1e-12), k
        assert f[2 * k, 1] == pytest.approx(fy, abs=tol, rel=1e-12), k
        assert st["f_dissipatedPower"][2 * k] == pytest.approx(p, abs=1e-14, rel=1e-12)
    assert f[8, 0] < 0.0 and expected(*PAIRS[4])[0] == 0.0           # cores apart, still pushed apart
