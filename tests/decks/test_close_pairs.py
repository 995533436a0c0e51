"""Close pairs (neigh_modify contact_distance_factor > 1; docs/pair_gran_meltable.md
"Contact history"): a pair that does not touch but lies within the factor times R_i + R_j
has its tangential spring cleared each step, as stock's history model clears it; the energy
the spring held becomes heat of that step.

Two grains touch (overlap 0.002) while one slides past the other without integration (the
spring grows, below the Coulomb limit); then the grain moves straight away at constant
velocity until the contact opens.  Oracle: the spring's energy 1/2 k_t |xi|^2 from the
history of the last touching step (compute pair/gran/local with contact_output yes), which
the two grains' dissipatedPower must hold, divided by dt, on the first step apart (and
nothing after it).  With the default factor 1 the opened pair is not close: no heat (its
spring stays until the next neighbour rebuild drops it, as stock keeps it; tested against
stock in test_meltable_vs_stock.py)."""
import numpy as np
import pytest

from lmprun import TWO_GRAINS, workdir
from meltable_post.readers.contacts import read_contact_steps
from meltable_post.readers.dump import read_steps
from meltable_post.drivers.run import run_deck

DT = 1e-4
DECK = TWO_GRAINS.format(newton="newton off").replace("-0.45 0 0", "-0.499 0 0").replace(
    "0.45 0 0", "0.499 0 0") + f"""
neighbor 0.2 bin
neigh_modify delay 0 contact_distance_factor ${{cdf}}
fix m1 all property/global youngsModulus peratomtype 1.0e4
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global meltViscosity peratomtype 1.0
pair_style gran model meltable tangential history contact_output yes
pair_coeff * *
timestep {DT}
group two id 2
compute contacts all pair/gran/local id history
# the spring loads: grain 2 slides (no integration), below the Coulomb limit
velocity two set 0 0.05 0.02
run 50
# then it leaves at constant velocity (no force integrated)
velocity two set 0.2 0 0
fix move two nve/sphere
fix still two setforce 0 0 0
dump contacts all local 1 contacts c_contacts[1] c_contacts[2] c_contacts[4] c_contacts[5] &
  c_contacts[6] c_contacts[12]
dump_modify contacts format "%.17g %.17g %.17g %.17g %.17g %.17g"
dump grains all custom 1 grains id x f_dissipatedPower
dump_modify grains sort id format "%d %.17g %.17g"
run 200
"""


def opening(cdf):
    wd = workdir(f"close_pairs/{cdf:g}")
    (wd / "in.deck").write_text(DECK)
    run_deck(wd / "in.deck", 1, wd, {"cdf": cdf}, timeout=120)
    contacts = read_contact_steps(wd / "contacts", "id history")
    grains = read_steps(wd / "grains")
    touching = [step for step, c in contacts.items() if len(c)]
    last = max(touching)
    assert touching == list(range(min(contacts), last + 1))      # touching, then apart for good
    c = contacts[last]
    xi = c.vector("shear")[0]
    energy = 0.5 * c["tangential_stiffness"][0] * (xi @ xi)
    power = {step: grains[step]["f_dissipatedPower"].sum() for step in grains if step > last}
    return energy, last, power


def test_the_spring_of_a_close_pair_becomes_heat():
    energy, last, power = opening(1.2)
    assert energy > 1e-7                      # the spring is loaded when the contact opens
    assert power[last + 1] * DT == pytest.approx(energy, rel=1e-12)
    assert all(p == 0. for step, p in power.items() if step > last + 1)


def test_without_close_reach_an_opened_spring_is_not_heat():
    energy, last, power = opening(1.0)
    assert energy > 1e-7
    assert all(p == 0. for p in power.values())
