"""fix melt/layer's bond_events file follows the fix of each run: a fix redefined
with another file writes the next events there, with the same file it goes on
appending, without bond_events it writes none (docs/fix_melt_layer.md).

Two touching grains (overlap 0.1) with melt layers D = 0.04 at theta_m and no
conduction: a heat sink freezes them, so Eq. 5 forms a bond on the first step
(solid overlap 0.02 > 0); a heat source of the same size then melts it away
after twice the freezing time; the sink again forms it anew."""
import pytest

from lmprun import TWO_GRAINS, workdir
from meltable_post.drivers.h5 import read_bond_events
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.run import run_deck

FORMED = MELT_LAYER.of("heat")("bonds_formed")

DECK = TWO_GRAINS.format(newton="newton off") + """
fix m1 all property/global youngsModulus peratomtype 1.0e4
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global meltViscosity peratomtype 1.0
fix t1 all property/global thermalConductivity peratomtype 0.0
fix t2 all property/global thermalCapacity peratomtype 1.0
fix t3 all property/global meltingTemperature peratomtype 1.0
fix t4 all property/global latentHeat peratomtype 1.0
pair_style gran model meltable tangential history
pair_coeff * *
fix heat all melt/layer theta0 0.0 bond_events ev_first.txt
run 0
set group all property/atom meltThickness 0.04
set group all property/atom Temp 1.0
set group all property/atom heatSource -0.01
timestep 1e-4
thermo_style custom step f_heat[10]
thermo 100
run 100
fix heat all melt/layer theta0 0.0 bond_events ${second}
set group all property/atom heatSource 0.01
run 300
fix heat all melt/layer theta0 0.0
set group all property/atom heatSource -0.01
run 300
"""


def events(path):
    ev = read_bond_events(path)
    modes = [m.decode() if isinstance(m, bytes) else str(m) for m in ev["mode"]]
    return list(zip(ev["step"].tolist(), modes))


@pytest.mark.parametrize("second", ["ev_second.txt", "ev_first.txt"])
def test_events_go_to_the_file_of_the_fix_of_each_run(second):
    wd = workdir(f"bond_events_file/{second}")
    (wd / "in.deck").write_text(DECK)
    blocks, _, _ = run_deck(wd / "in.deck", 1, wd, {"second": second}, timeout=120)
    first = events(wd / "ev_first.txt")
    if second == "ev_second.txt":
        # the first file keeps the formation of the first run, the second gets the melting
        assert first == [(1, "formed")]
        assert events(wd / "ev_second.txt") == [(201, "melted")]
    else:
        # the same file: not truncated by the redefinition, both events in it
        assert first == [(1, "formed"), (201, "melted")]
    # the last run forms the bond again (freezing from step 401: its bonds-formed count rises)
    # but asked for no file
    last = blocks[-1][FORMED]
    assert last[-1] > last[0], last
    assert not any(step > 400 for step, _ in first)
