"""fix melt/layer's output 16 (melt_elastic_release) at the edge of its group: two grains held in
place with a solid overlap, one of them heated by a constant source until its surface melts.  As
its melt layer grows the solid overlap shrinks, and the elastic energy of Eq. 3 that the change
frees without work is booked step by step; summed over the run it must be the closed form
U(0, 0) - U(D_1, D_2), U = 2/5 E* sqrt(R*_s) delta_s^(5/2) with R*_s over the two solid cores
(docs/model.md 10.7), whether the heated grain is the first or the second of the pair, whether
the other grain is in the fix's group (a gouge grain) or not (a wall grain: the Eq. 5 pass
still visits the contact with `ledger yes`), on 1 rank and on 2 (each grain on its own rank: the
pair is then evaluated on both, each counting half).  Oracle: the closed form in numpy from the
final melt thicknesses the run reports.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.run import run_deck

HEAT = MELT_LAYER.of("heat")

E, NU, R, GAP = 1.0e4, 0.3, 0.5, 0.9   # grains of diameter 1 at a distance 0.9: overlap 0.1
STEPS = 6000
DECK = """units lj
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors {grid}
region box block -2 2 -2 2 -2 2 units box
create_box 2 box
create_atoms 1 single -{half} 0 0 units box
create_atoms 2 single {half} 0 0 units box
set group all density 1.0 diameter 1.0
group hot id {hot}
group heated {group}
fix m1 all property/global youngsModulus peratomtype {E} {E}
fix m2 all property/global poissonsRatio peratomtype {nu} {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
fix m5 all property/global meltViscosity peratomtype 1.0e-3 1.0e-3
fix t1 all property/global thermalConductivity peratomtype 0.1 0.1
fix t2 all property/global thermalCapacity peratomtype 1.0 1.0
fix t3 all property/global meltingTemperature peratomtype 1.0 1.0
fix t4 all property/global latentHeat peratomtype 1.0 1.0
neighbor 0.1 bin
neigh_modify delay 0
pair_style gran model meltable tangential history
pair_coeff * *
timestep 1.0e-4
fix heat heated melt/layer theta0 0.0 ledger yes
run 0
set group hot property/atom heatSource 1.0
variable d1 equal f_meltThickness[1]
variable d2 equal f_meltThickness[2]
thermo_style custom step v_d1 v_d2 {outputs}
thermo_modify format float %.17g
thermo {steps}
run {steps}
"""


def elastic_energy(d1, d2):
    """Eq. 3's energy of the contact, no bond: 2/5 E* sqrt(R*_s) delta_s^(5/2) (0 without overlap)."""
    e_star = 4.0 / 3.0 / (2.0 * (1.0 - NU * NU) / E)
    core1, core2 = R - d1, R - d2
    delta_s = 2.0 * R - GAP - (d1 + d2)
    if delta_s <= 0.0:
        return 0.0
    return 0.4 * e_star * math.sqrt(core1 * core2 / (core1 + core2)) * delta_s ** 2.5


@pytest.mark.parametrize("nranks", [1, 2])
@pytest.mark.parametrize("hot,group", [(1, "id 1"), (2, "id 2"), (1, "type 1 2")],
                         ids=["first_heated_other_outside", "second_heated_other_outside", "both_in_group"])
def test_melt_release_is_the_closed_form(hot, group, nranks):
    wd = workdir(f"melt_release_edge/{hot}_{group.replace(' ', '_')}_np{nranks}")
    outputs = HEAT.refs("melt_elastic_release")
    deck = wd / "in.deck"
    deck.write_text(DECK.format(grid="2 1 1" if nranks == 2 else "1 1 1", half=GAP / 2, hot=hot, group=group,
                                E=E, nu=NU, outputs=outputs, steps=STEPS))
    blocks, text, _ = run_deck(deck, nranks, wd)
    row = blocks[-1]
    d1, d2 = row["d1"][-1], row["d2"][-1]
    heated, other = (d1, d2) if hot == 1 else (d2, d1)
    # the heated grain melted a good part of the overlap, the other none
    assert 0.02 < heated < 0.08 and other == 0.0, (d1, d2)
    release = row[HEAT("melt_elastic_release")][-1]
    expected = elastic_energy(0.0, 0.0) - elastic_energy(d1, d2)
    assert expected > 0.3 * elastic_energy(0.0, 0.0)
    np.testing.assert_allclose(release, expected, rtol=1e-9)
