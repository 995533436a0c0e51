"""Solid bonds (docs/model.md section 3, docs/pair_gran_meltable.md "Bonds"): the
shear, bending and twisting springs of the bond disc and the Mohr-Coulomb
breakage, against closed forms, on 1 and 2 MPI ranks.

Two grains (R = 0.5, overlap 0.03, E = 1e4, nu = 0.3) each carry a melt layer
D0 = 0.005 that a constant heat sink freezes (in.bond); the bond forms with
delta_b = 2 D0 = 0.01 at the solid overlap delta_s = 0.03, so a_b = 0.05 and
the bond is compressed by F_n = E* (a_s delta_s - a_b delta_b).  Then fix
move loads it kinematically (no dynamics; restitution 1, so no dashpots):

- tension: grain 2 pulled along n.  Eq. 3 holds on both branches, the force
  is continuous through delta_s = delta_b, and the bond breaks (mode
  tension) at the first step with 3/2 E* a_b (delta_b - delta_s) >= sigma_U A.
- shear: grain 2 moved across n.  The bond's shear spring is the imposed
  displacement; it breaks (mode shear) when K_s |xi| / A reaches the
  Mohr-Coulomb strength sigma_U + mu F_n / A under the (exact, geometric)
  compression F_n.
- bending: the grains spin in opposite senses about z: the moment on each is
  K_b theta (K_b = 3/8 E* a_b^3), and it breaks (tension) when
  4 M / (pi a_b^3) - F_n / A >= sigma_U.
- twisting: grain 2 spins about n: M = K_w theta (K_w = lambda 3/4 E* a_b^3,
  lambda = 4 G_eff / Y_eff), broken (shear) when 2 M / (pi a_b^3) >=
  sigma_U + mu F_n / A.

"Within one step": the break step equals the first step at which the closed
form says the criterion holds, to +-1 (the shear case's spring differs from
the displacement by O(angle^2) ~ 1e-4, a fraction of a step).
"""
import math
from pathlib import Path

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_contact_steps
from meltable_post.readers.dump import read_steps
from meltable_post.drivers.h5 import read_bond_events
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.bond"
CONTACTS = deck_keywords(DECK)      # compute pair/gran/local of in.bond's dump local
HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.bond
R, DELTA, D0 = 0.5, 0.03, 0.005
E, NU, MU, SIGMA_U = 1.0e4, 0.3, 0.5, 100.0
Y_EFF = E / (2 * (1 - NU**2))
G_EFF = E / (2 * 2 * (2 - NU) * (1 + NU))
E_STAR = 4 / 3 * Y_EFF
LAMBDA = 4 * G_EFF / Y_EFF
DB = 2 * D0
RS = R / 2
A_B = math.sqrt(RS * DB)
AREA = math.pi * A_B**2
DT, NFREEZE = 1e-4, 400
K_SHEAR = LAMBDA * 1.5 * E_STAR * A_B
K_BEND = 3 / 8 * E_STAR * A_B**3
K_TWIST = LAMBDA * 3 / 4 * E_STAR * A_B**3


def eq3(ds, db=DB, rs=RS):
    a_b = math.sqrt(rs * db) if db > 0 else 0.0
    if db > 0 and ds <= db:
        return 1.5 * E_STAR * a_b * (ds - db)
    if ds <= 0:
        return 0.0
    return E_STAR * (math.sqrt(rs * ds) * ds - a_b * db)


F_REST = eq3(DELTA)        # compression of the fresh bond


def read_events(path):
    """[(step, tag1, tag2, mode)] of a bond events file (read by its header's names)."""
    ev = read_bond_events(path)
    return [(int(step), int(t1), int(t2), mode.decode()) for step, t1, t2, mode
            in zip(ev["step"], ev["tag1"], ev["tag2"], ev["mode"])]


def run_bond(name, grains, load, nload, nranks, strength, rest=1.0, every=1, box=1.5):
    wd = workdir(f"bond.{name}.{nranks}")
    write_data(str(wd / "grains.data"), grains, ((-box, box), (-1.5, 1.5), (-1.5, 1.5)), ntypes=2)
    (wd / "load.in").write_text(load + "\n")
    v = dict(data="grains.data", melt=D0, sink=-1.0, dt=DT, nfreeze=NFREEZE, nload=nload, every=every,
             s11=strength[0], s12=strength[1], s21=strength[2], s22=strength[3], rest=rest, mu=MU, load="load.in",
             state="state", contacts="contacts", events="events")
    blocks, text, _ = run_deck(DECK, nranks, wd, v)
    # contacts: {step: Contacts} of the dump local of in.bond
    contacts = read_contact_steps(wd / "contacts", CONTACTS)
    return dict(dir=wd, blocks=blocks, state=read_steps(wd / "state"), contacts=contacts,
                events=read_events(wd / "events"))


def pair_grains():
    x = R - DELTA / 2
    return [Grain(1, 2 * R, 1.0, -x, 0, 0), Grain(1, 2 * R, 1.0, x, 0, 0)]


SPEED = 0.025 / (3000 * DT)            # tension / shear pull speed
OMEGA = 0.6 / (3000 * DT)              # spin rate of the bending / twisting runs
LOADS = {
    "tension": ("group g2 id 2\nfix load g2 move linear %r 0 0" % SPEED, 3000),
    "shear": ("group g2 id 2\nfix load g2 move linear 0 %r 0" % SPEED, 3000),
    # each grain spins about its own centre, opposite senses: relative rate 2*omega/2
    "bending": ("group g1 id 1\ngroup g2 id 2\n"
                f"fix r1 g1 move rotate {-(R - DELTA / 2)!r} 0 0 0 0 1 {4 * math.pi / OMEGA!r}\n"
                f"fix r2 g2 move rotate {R - DELTA / 2!r} 0 0 0 0 -1 {4 * math.pi / OMEGA!r}", 3000),
    "twisting": ("group g2 id 2\n"
                 f"fix r2 g2 move rotate {R - DELTA / 2!r} 0 0 1 0 0 {2 * math.pi / OMEGA!r}", 3000),
    # a strong bond pulled beyond touching (delta < 0), with a neighbour-list
    # rebuild every step: LIGGGHTS carries only touching pairs' history
    # through a rebuild, the pair style must put the bond back
    "tension_apart": ("group g2 id 2\nneigh_modify every 1 delay 0 check no\n"
                      "fix load g2 move linear %r 0 0" % SPEED, 7000),
}
STRENGTH = {"tension_apart": 20 * SIGMA_U}


@pytest.fixture(scope="module", params=[(case, n) for case in LOADS for n in (1, 2)],
                ids=lambda p: f"{p[0]}-{p[1]}rank")
def run(request):
    case, nranks = request.param
    load, nload = LOADS[case]
    return case, run_bond(case, pair_grains(), load, nload, nranks, [STRENGTH.get(case, SIGMA_U)] * 4)


def load_of_step(case, k):
    """Closed-form state after k loading steps: (delta_s, F_n, criterion holds, expected mode)."""
    if case in ("tension", "tension_apart"):
        ds = DELTA - SPEED * k * DT
        fn = eq3(ds)
        return ds, fn, -fn / AREA >= STRENGTH.get(case, SIGMA_U), "tension"
    if case == "shear":
        d = SPEED * k * DT
        ds = 2 * R - math.hypot(2 * R - DELTA, d)
        fn = eq3(ds)
        return ds, fn, K_SHEAR * d / AREA >= SIGMA_U + MU * max(fn, 0) / AREA, "shear"
    theta = OMEGA * k * DT
    fn = F_REST
    if case == "bending":
        return DELTA, fn, 4 * K_BEND * theta / (math.pi * A_B**3) - fn / AREA >= SIGMA_U, "tension"
    return DELTA, fn, 2 * K_TWIST * theta / (math.pi * A_B**3) >= SIGMA_U + MU * fn / AREA, "shear"


def predicted_break(case, nload):
    for k in range(1, nload + 1):
        if load_of_step(case, k)[2]:
            return k
    raise AssertionError("no break predicted")


def normal_force(c, s):
    """Signed normal force of the one contact of `c` (> 0 repulsive) from its force_normal vector."""
    x = s.cols("x", "y", "z")                    # rows sorted by id
    d = x[int(c["id_i"][0]) - 1] - x[int(c["id_j"][0]) - 1]
    return float(np.dot(c.vector("force_normal")[0], d / np.linalg.norm(d)))


def test_bond_formed_by_freezing(run):
    case, r = run
    c = r["contacts"][NFREEZE + 1]
    assert len(c) == 1
    assert c["delta_b"][0] == pytest.approx(DB, rel=1e-9)      # delta_b = D_1 + D_2
    # all melt frozen: delta_s is the whole overlap (after the first load step)
    assert c["delta_s"][0] == pytest.approx(load_of_step(case, 1)[0], rel=1e-9)
    formed = [e for e in r["events"] if e[3] == "formed"]
    assert len(formed) == 1 and formed[0][1:3] == (1, 2) and formed[0][0] <= NFREEZE


def test_breaks_within_one_step_of_closed_form(run):
    case, r = run
    nload = LOADS[case][1]
    k_pred = predicted_break(case, nload)
    breaks = [e for e in r["events"] if e[3] in ("tension", "shear")]
    assert len(breaks) == 1, breaks
    step, t1, t2, mode = breaks[0]
    assert (t1, t2) == (1, 2)
    assert mode == load_of_step(case, k_pred)[3]
    assert abs((step - NFREEZE) - k_pred) <= 1, (step - NFREEZE, k_pred)
    # the counters of fix melt/layer
    last = r["blocks"][-1]
    broken = (last[HEAT("bonds_broken_tension")][-1], last[HEAT("bonds_broken_shear")][-1])
    assert broken == ((1, 0) if mode == "tension" else (0, 1))
    assert last[HEAT("bonds")][-1] == 0                           # no bond left
    if case == "tension_apart":      # apart: not listed by compute pair/gran/local
        assert len(r["contacts"][step + 1]) == 0
        return
    # the failure index rose towards 1 and the bond is gone after the break
    before = r["contacts"][step - 1]
    assert 0.98 < before["bond_failure_index"][0] < 1.0
    assert r["contacts"][step + 1]["delta_b"][0] == 0.0


def test_loads_follow_closed_form_until_break(run):
    case, r = run
    step_break = [e for e in r["events"] if e[3] in ("tension", "shear")][0][0]
    for step in range(NFREEZE + 10, step_break - 1, 97):
        k = step - NFREEZE
        ds, fn, _, _ = load_of_step(case, k)
        if len(r["contacts"][step]) == 0:          # tension_apart beyond touching: see below
            assert case == "tension_apart" and ds < 0
            continue
        c, s = r["contacts"][step], r["state"][step]            # c: the one contact
        fn_code = normal_force(c, s)
        assert fn_code == pytest.approx(fn, rel=1e-9, abs=1e-9)
        if case == "shear":
            # the bond spring is the imposed displacement (to O(angle^2))
            assert np.linalg.norm(c.vector("bond_shear")[0]) == pytest.approx(SPEED * k * DT, rel=1e-3)
        if case == "bending":
            theta = OMEGA * k * DT
            assert np.linalg.norm(c.vector("bond_roll")[0]) == pytest.approx(theta, rel=1e-9)
            # moment on grain 1 about z: the bending spring alone (no shear: vtr = 0)
            assert abs(s["tqz"][0]) == pytest.approx(K_BEND * theta, rel=1e-9)
            assert abs(s["tqx"][0]) < 1e-9 * K_BEND * theta and abs(s["tqy"][0]) < 1e-9 * K_BEND * theta
        if case == "twisting":
            theta = OMEGA * k * DT
            assert abs(c["bond_twist"][0]) == pytest.approx(theta, rel=1e-9)
            assert abs(s["tqx"][0]) == pytest.approx(K_TWIST * theta, rel=1e-9)
            assert abs(s["tqx"][1]) == pytest.approx(K_TWIST * theta, rel=1e-9)


def test_bond_holds_beyond_touching_through_rebuilds(run):
    case, r = run
    if case != "tension_apart":
        pytest.skip("tension_apart run only")
    step_break = [e for e in r["events"] if e[3] == "tension"][0][0]
    apart = [s for s in range(NFREEZE + 1, step_break) if DELTA - SPEED * (s - NFREEZE) * DT < -0.005]
    assert len(apart) > 100                                   # many steps (and rebuilds) apart
    for step in apart[::37]:
        c = r["contacts"]
        # the pair is not in compute pair/gran/local beyond touching; the
        # forces on the grains are the bond's tension (Eq. 3, tension branch)
        s = r["state"][step]
        fx_on_2 = s["fx"][1]
        assert fx_on_2 == pytest.approx(eq3(DELTA - SPEED * (step - NFREEZE) * DT), rel=1e-9)


def test_tension_force_continuous_through_crossover(run):
    case, r = run
    if case != "tension":
        pytest.skip("tension run only")
    k_cross = (DELTA - DB) / (SPEED * DT)                     # delta_s = delta_b here
    ks = range(int(k_cross) - 30, int(k_cross) + 30)
    f = np.array([normal_force(r["contacts"][NFREEZE + k], r["state"][NFREEZE + k]) for k in ks])
    expect = np.array([eq3(DELTA - SPEED * k * DT) for k in ks])
    assert np.allclose(f, expect, rtol=1e-9, atol=1e-9)
    # no jump: each step changes the force by at most the stiffness times the step
    k_max = 1.5 * E_STAR * math.sqrt(RS * (DB + 32 * SPEED * DT))
    assert np.abs(np.diff(f)).max() <= 1.0001 * k_max * SPEED * DT
    assert f[0] > 0 > f[-1]                                   # compression, then tension


# ---- bonding again after a break --------------------------------------------

def test_broken_contact_bonds_again_at_next_freezing():
    """A bond pulled to its strength breaks (the grains still touch); the
    contact goes on as an ordinary one.  Heating then melts a layer on both
    grains, a sink freezes it again, and the same pair bonds anew."""
    load = ("group g2 id 2\nfix load g2 move linear %r 0 0\nrun 2600\nunfix load\n"
            "set group all property/atom heatSource 1.0\nrun 3000\n"
            "set group all property/atom heatSource -1.0" % SPEED)
    r = run_bond("rebond", pair_grains(), load, 1000, 1, [SIGMA_U] * 4)
    modes = [e[3] for e in r["events"] if e[1:3] == (1, 2)]
    assert modes == ["formed", "tension", "formed"], r["events"]
    assert r["events"][2][0] > NFREEZE + 2600 + 3000             # during the last freezing
    c = r["contacts"][max(r["contacts"])]
    assert len(c) == 1 and c["delta_b"][0] > 0                    # bonded again at the end


def test_unbreakable_bond_stretched_past_half_skin_breaks_with_warning():
    """Without a break before, a bond whose gap exceeds half the neighbour
    skin (0.2 in in.bond) breaks in tension, with a warning: the next
    rebuild could drop the pair from the neighbour list."""
    speed = 1.0
    r = run_bond("stretch", pair_grains(), "group g2 id 2\nfix load g2 move linear %r 0 0" % speed, 2000, 2,
                 [1e12] * 4)
    breaks = [e for e in r["events"] if e[3] in ("tension", "shear")]
    assert len(breaks) == 1 and breaks[0][3] == "tension"
    gap = speed * (breaks[0][0] - NFREEZE) * DT - DELTA      # r - (R_1 + R_2) at the break
    assert 0.1 - 1e-9 < gap < 0.1 + 1.01 * speed * DT     # the first step beyond 0.1
    log = (Path(r["dir"]) / "log.liggghts").read_text()
    assert "WARNING" in log and "half the neighbor skin" in log


# ---- a bonded chain across the rank boundary --------------------------------

CHAIN = 6
CHAIN_SPEED = 0.07 / (4000 * DT)


def chain_run(nranks):
    x0 = (2 * R - DELTA)
    xs = [(k - (CHAIN - 1) / 2) * x0 for k in range(CHAIN)]
    # types 1 1 1 2 2 2: the one (1, 2) bond, grains 3-4, straddles x = 0,
    # the boundary between the two ranks; it is the weak one
    grains = [Grain(1 if k < CHAIN // 2 else 2, 2 * R, 1.0, xs[k], 0, 0) for k in range(CHAIN)]
    load = ("group left id 1\ngroup right id %d\ngroup inner id 2:%d\n"
            "fix load_l left move linear %r 0 0\nfix load_r right move linear %r 0 0\n"
            "fix inner inner nve/sphere" % (CHAIN, CHAIN - 1, -CHAIN_SPEED, CHAIN_SPEED))
    return run_bond("chain", grains, load, 4000, nranks, [1e6, SIGMA_U, SIGMA_U, 1e6], rest=0.5, box=4.0)


@pytest.fixture(scope="module")
def chains():
    return {n: chain_run(n) for n in (1, 2)}


def test_chain_breaks_at_same_step_on_1_and_2_ranks(chains):
    ev = {n: [e for e in r["events"] if e[3] in ("tension", "shear")] for n, r in chains.items()}
    assert len(ev[1]) == 1 and ev[1][0][1:] == (3, 4, "tension"), ev[1]
    assert ev[2] == ev[1]
    assert [e for e in chains[2]["events"] if e[3] == "formed"] == \
           [e for e in chains[1]["events"] if e[3] == "formed"]
    # the trajectories agree to round-off (forces summed in another order)
    s1, s2 = chains[1]["state"], chains[2]["state"]
    for step in sorted(s1)[::200]:
        assert np.allclose(s1[step].cols("x", "y", "z"), s2[step].cols("x", "y", "z"), rtol=0, atol=1e-9)


def test_chain_force_continuous_at_crossover(chains):
    """The force the chain puts on its pulled end grain passes from
    compression to tension without a jump."""
    r = chains[1]
    step_break = [e for e in r["events"] if e[3] == "tension"][0][0]
    steps = [s for s in sorted(r["state"]) if NFREEZE < s < step_break]
    fx = np.array([r["state"][s]["fx"][CHAIN - 1] for s in steps])      # on the right end grain
    assert fx[0] < 0 < fx[-1] or fx[0] > 0 > fx[-1]
    # compression pushes the right end to +x at the start, tension pulls it back at the end
    assert fx[0] > 0 and fx[-1] < 0
    cross = int(np.argmax(fx < 0))
    jumps = np.abs(np.diff(fx))
    window = jumps[max(cross - 200, 0):cross + 200]
    assert jumps[cross - 1] <= 3 * np.median(window) + 1e-12
