"""Rank-count invariance of the fault shear cell (examples/shear_cell/in.shear_cell,
the paper preset of meltable_post.drivers.params with a low melting point so that the
grains melt and weld early): the same run on 1, 2 and 4 MPI ranks (4 is
oversubscribed on a 2-core machine; meltable_post.base.launch.mpi_env allows it).
The oracle of each rank count is the other rank counts.

Why the runs differ at all: with `newton off` every rank sums the forces,
heat and melt of its grains over its own neighbour list, whose order depends
on the domain decomposition, so the sums differ in the last bit.  The gouge
is chaotic and amplifies such round-off exponentially.  Measured (1 vs 2 and
1 vs 4 ranks, h/Delta = 3, theta_m - theta_0 = 0.01, dumps every 500
steps): the largest difference, relative to its scale, grows from ~1e-12 at
step 500 to ~2e-10 at step 2,000 and ~6e-9 at step 4,000, then jumps to
~1e-6 by step 5,000 (an e-folding every ~300 steps, then faster).  Hence:

(a) Short run, SHORT_STEPS = 2,000 steps (grains melting and bonding from
    step ~200): the final per-atom state (x, v, Temp, meltThickness, read
    by column name from the deck's dump) agrees to BOUND = 1e-8 of each
    quantity's scale (positions: of the grain diameter, minimum image in the
    periodic x and z; v, Temp, meltThickness: of the largest |value| in the
    1-rank run): ~50 times the measured round-off (<= 2e-10).  A control
    run on 1 rank with the friction coefficient changed by 1e-7 of itself
    must exceed the bound (measured: 3e-5 of v, 9e-7 grain diameters): the
    comparison can fail, and an error of the decomposition (a missing ghost,
    a pair counted twice, a ghost's stale melt thickness) would have to be
    far smaller than that change of mu to pass.

(b) A run through a slip with melting (h/Delta = 3: the spring loads the
    gouge to its peak stress at t ~ 30, SLIP_STEPS = 40,000 steps;
    theta_m - theta_0 = 0.1): the trajectories decorrelate long before the
    slip, so the oracle is statistical.  Compared between the rank counts,
    each against 1 rank: the stress drop (the drive stress
    K_D (x_D - x_w) / sigma from its peak to its lowest value after the
    peak), the time of the peak, the peak melt fraction and the bonds formed
    (cumulative, fix melt/layer).  Measured over six chaotic realisations
    (1, 2 and 4 ranks, and three 1-rank runs with mu changed by 1e-10, 2e-10,
    3e-10 of itself): drop 0.325-0.358, t_peak 29.6-30.3, peak melt fraction
    0.072-0.078, bonds formed 603,000-652,000: largest pairwise spread 10 %,
    2 %, 9 %, 8 %.  Tolerances: 20 % for drop, melt fraction and bonds
    formed (twice the largest spread seen), 10 % for t_peak (five times).
    They catch a change of the physics: a 2-rank run with the latent heat
    doubled (peak melt fraction -53 %) fails, and one with mu = 0.4
    instead of 0.5 just fails (drop -21 %, peak melt fraction -20.4 %).  Each run must also be
    a slip with melting: a drop of more than half the peak, the wall faster
    than 2.5 v_D, more than 1 % of the meltable volume molten, bonds formed
    and broken.

Runtime: 93 s on 2 cores shared with another job that kept both busy (less
on idle cores).  docs/reliability.md has the measured numbers.
"""
import numpy as np
import pytest

from meltable_post.readers.dump import read_last
from meltable_post.drivers.run import run_deck
from shear_cell import DECK, HEAT, WALL, prepare, write_params

RANKS = (1, 2, 4)
PRESET = dict(G=1.0, M=0.5)          # the preset's point (h/Delta below)

SHORT_STEPS = 2000
SHORT_DTHETA_M = 0.01                # theta_m - theta_0 (theta_0 = 0): melting from step ~500
BOUND = 1e-8
CONTROL_MU = 1e-7                    # relative change of mu in the control run

SLIP_STEPS = 40000
SLIP_H_OVER_DELTA = 3.0
SLIP_DTHETA_M = 0.1
TOLERANCE = {"stress_drop": 0.20, "t_peak": 0.10, "peak_melt_fraction": 0.20, "bonds_formed": 0.20}


def run_shipped(wd, nranks, params, out, **variables):
    """The shipped deck, one run (restart_every 0), on `nranks` ranks; its thermo."""
    v = {"data": "prepared.data", "params": params, "out": out, "restart_every": 0, **variables}
    blocks, _, _ = run_deck(DECK, nranks, wd, v, log=f"log.{out}")
    return blocks[-1]


def state_differences(a, b, geo):
    """Largest difference of each per-atom quantity between two snapshots,
    relative to its scale (positions: the grain diameter, 1; the others: the
    largest |value| of `a`)."""
    a, b = a.sorted_by("id"), b.sorted_by("id")
    np.testing.assert_array_equal(a["id"], b["id"])
    d = a.cols("x", "y", "z") - b.cols("x", "y", "z")
    for axis, length in ((0, geo["lx"]), (2, geo["lz"])):       # periodic: minimum image
        d[:, axis] -= length * np.round(d[:, axis] / length)
    out = {"x": float(np.abs(d).max())}
    for name, cols in (("v", ("vx", "vy", "vz")), ("Temp", ("f_Temp",)),
                       ("meltThickness", ("f_meltThickness",))):
        va, vb = a.cols(*cols), b.cols(*cols)
        scale = np.abs(va).max()
        assert scale > 0, f"{name} is zero everywhere: nothing to compare"
        out[name] = float(np.abs(va - vb).max() / scale)
    return out


@pytest.fixture(scope="module")
def cell():
    return prepare("rank_invariance")


@pytest.fixture(scope="module")
def short(cell):
    wd, geo = cell
    p = write_params(wd / "params.short.in", {"theta_m": SHORT_DTHETA_M}, SHORT_STEPS, 100, SHORT_STEPS,
                     h_over_delta=SLIP_H_OVER_DELTA, **PRESET)
    states, thermo = {}, {}
    for n in RANKS:
        thermo[n] = run_shipped(wd, n, "params.short.in", f"short.{n}")
        states[n] = read_last(wd / f"short.{n}.grains")
    run_shipped(wd, 1, "params.short.in", "short.control", mu=repr(p["mu"] * (1 + CONTROL_MU)))
    states["control"] = read_last(wd / "short.control.grains")
    return geo, states, thermo


def test_short_run_melts_and_bonds(short):
    _, states, thermo = short
    assert all(s.step == SHORT_STEPS for s in states.values())
    th = thermo[1]
    assert th[HEAT("melt_fraction")][-1] > 0 and th[HEAT("bonds_formed")][-1] > 0


@pytest.mark.parametrize("nranks", RANKS[1:])
def test_final_state_within_round_off(short, nranks):
    geo, states, _ = short
    diff = state_differences(states[1], states[nranks], geo)
    print(f"1 vs {nranks} ranks after {SHORT_STEPS} steps: {diff}")
    for name, value in diff.items():
        assert value < BOUND, f"{name}: 1 vs {nranks} ranks differ by {value:.3g} of its scale"


def test_bound_catches_a_small_change(short):
    geo, states, _ = short
    diff = state_differences(states[1], states["control"], geo)
    print(f"1 rank vs mu * (1 + {CONTROL_MU:g}): {diff}")
    assert max(diff.values()) > BOUND


def slip_statistics(th, p):
    drive = p["kd"] * (th[WALL("driver_x")] - th[WALL("wall_x")]) / p["sigma"]
    k = int(np.argmax(drive))
    return {"peak": drive[k], "stress_drop": drive[k] - drive[k:].min(), "t_peak": th["Time"][k],
            "peak_wall_velocity": th[WALL("wall_vx")].max(),
            "peak_melt_fraction": th[HEAT("melt_fraction")].max(),
            "bonds_formed": th[HEAT("bonds_formed")][-1],
            "bonds_broken": th[HEAT("bonds_broken_tension")][-1] + th[HEAT("bonds_broken_shear")][-1]}


@pytest.fixture(scope="module")
def slip(cell):
    wd, _ = cell
    p = write_params(wd / "params.slip.in", {"theta_m": SLIP_DTHETA_M}, SLIP_STEPS, 100, SLIP_STEPS,
                     h_over_delta=SLIP_H_OVER_DELTA, **PRESET)
    return p, {n: slip_statistics(run_shipped(wd, n, "params.slip.in", f"slip.{n}"), p) for n in RANKS}


@pytest.mark.parametrize("nranks", RANKS)
def test_run_is_a_slip_with_melting(slip, nranks):
    p, stats = slip
    s = stats[nranks]
    print(f"{nranks} ranks: {s}")
    assert s["stress_drop"] > 0.5 * s["peak"]
    assert s["peak_wall_velocity"] > 2.5 * p["vd"]
    assert s["peak_melt_fraction"] > 0.01
    assert s["bonds_formed"] > 0 and s["bonds_broken"] > 0


@pytest.mark.parametrize("nranks", RANKS[1:])
@pytest.mark.parametrize("name", sorted(TOLERANCE))
def test_slip_statistics_agree(slip, nranks, name):
    _, stats = slip
    a, b = stats[1][name], stats[nranks][name]
    assert abs(b - a) <= TOLERANCE[name] * abs(a), \
        f"{name}: {a:.6g} (1 rank) vs {b:.6g} ({nranks} ranks), tolerance {TOLERANCE[name]:.0%}"
