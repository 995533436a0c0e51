"""Bonding by solidification (docs/model.md section 6, paper Eq. 5) and the bonded
branch of the force law (Eq. 3).

Two touching grains at fixed positions: grain 1 carries a melt layer D0
(at theta_m), grain 2 is solid and cold.  Conduction freezes the melt;
Eq. 5, d delta_b = -(dD_1 + dD_2), integrates to delta_b = D0 (the solid
overlap is larger, so the cap does not bite).  Then the grains are pulled
apart in steps: the contact force must follow Eq. 3 on both branches,
compression above delta_b and tension 3/2 E* a_b (delta_s - delta_b) below
it, down to delta_s ~ 0.  Same on 1 and 2 ranks (the pair straddles the
rank boundary on 2).
"""
import math

import pytest

from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_last_contacts
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.packing import Grain
from thermal import DECK, run_thermal

R, DELTA, D0, E, NU = 0.5, 0.03, 0.02, 1.0e4, 0.3
E_STAR = 4 / 3 * E / (2 * (1 - NU**2))
HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.thermal
PULLS = [0.005, 0.010, 0.015, 0.020, 0.025, 0.029]
CONTACTS = deck_keywords(DECK)       # compute pair/gran/local of in.thermal


def eq3(delta_s, delta_b, rs):
    a_b = math.sqrt(rs * delta_b)
    if delta_s > delta_b:
        return E_STAR * (math.sqrt(rs * delta_s) * delta_s - a_b * delta_b)
    return 1.5 * E_STAR * a_b * (delta_s - delta_b)


@pytest.fixture(scope="module", params=[1, 2])
def result(request):
    wd = workdir(f"bond_by_freezing.{request.param}")
    grains = [Grain(1, 2 * R, 1.0, -(R - DELTA / 2), 0, 0), Grain(1, 2 * R, 1.0, R - DELTA / 2, 0, 0)]
    stage2, done = [], 0.0
    for k, s in enumerate(PULLS):
        stage2 += [f"displace_atoms g1 move {-(s - done)!r} 0 0 units box", "run 0",
                   f"write_dump all local pull.{k} c_contacts[1] c_contacts[2] c_contacts[4] "
                   "c_contacts[10] c_contacts[11] modify format \"%.17g %.17g %.17g %.17g %.17g\""]
        done = s
    blocks, dumps = run_thermal(
        wd, grains, request.param,
        ["set atom 1 property/atom meltThickness 0.02", "set atom 2 property/atom Temp 0.0",
         "group g1 id 1"], box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)),
        stage2="\n".join(stage2), k=1.0, cp=1.0, theta_m=1.0, theta0=0.0, dt=1e-3,
        nsteps=20000, every=20000)
    pulls = []
    for k in range(len(PULLS)):
        pulls.append(read_last_contacts(wd / f"pull.{k}", CONTACTS))    # the one contact
    return blocks, dumps, pulls


def test_melt_froze_and_bond_formed(result):
    blocks, dumps, _ = result
    a = dumps[-1]
    assert a["f_meltThickness"][0] == 0.0 and a["f_meltThickness"][1] == 0.0   # all melt frozen
    assert a["f_Temp"][0] < 1.0 and a["f_Temp"][1] < 1.0                       # both below theta_m
    b = blocks[0] if len(blocks) == 1 else [x for x in blocks if HEAT("bonds") in x][0]
    assert b[HEAT("bonds")][-1] == 1 and b[HEAT("bonds_formed")][-1] == 1 and b[HEAT("bonds_melted")][-1] == 0


def test_bond_overlap_is_eq5(result):
    _, _, pulls = result
    # delta_b stays D0 through all pulls (no melt change any more)
    for c in pulls:
        assert c["delta_b"][0] == pytest.approx(D0, rel=1e-12)


@pytest.mark.parametrize("k", range(len(PULLS)))
def test_force_follows_eq3_on_both_branches(result, k):
    _, _, pulls = result
    c = pulls[k]
    delta_s = DELTA - PULLS[k]
    rs = R * R / (2 * R)
    expected = eq3(delta_s, D0, rs)
    # force_normalx: x component of the normal force on the pair's first
    # grain; repulsion pushes grain 1 to -x and grain 2 to +x
    fx = c["force_normalx"][0]
    repulsion = -fx if int(c["id_i"][0]) == 1 else fx
    assert repulsion == pytest.approx(expected, rel=1e-9, abs=1e-12)
    if delta_s < D0:
        assert expected < 0                                 # held in tension by the bond
    assert c["contact_radius"][0] == pytest.approx(math.sqrt(rs * (DELTA - PULLS[k])), rel=1e-9)
