"""The soak's shortened CI variant (bench/soak.py; docs/reliability.md, "Soak"): two of its regime
points of the paper preset in the walled cell (cyclic G = 1, M = 0.8; fully melting G = 30,
M = 0.3 with contain yes) and the periodic cell's cyclic point (G = 1, M = 0.3) (the non-melting
points differ from the cyclic ones only in constants that do not act on the grains before
melting) for 20,000 steps each instead of 10^6, with the same checks:
every thermo value finite, no lost grain, the run complete, melt thickness in [0, f R], no grain
below theta_0, the heat content never rising by more than the heat generated, no negative heat power at
any thermo row, and the whole energy ledger (tests/decks/
shear_cell.py cell_ledger) closed within 10 % of the driver work.  The ledger's mismatch is first
order in dt (tests/decks/test_shear_cell_ledger.py); at the preset's dt, about 2.5 times the
ledger test's, the soak measured -5.7 % to -6.4 % (docs/reliability.md).
"""
import sys

import pytest

from lmprun import workdir
from meltable_post.base.launch import REPO, lmp_executable

sys.path.insert(0, str(REPO / "bench"))
from soak import run_point  # noqa: E402

STEPS = 20000


@pytest.mark.parametrize("cell,name", [("walls", "cyclic"), ("walls", "fully"), ("periodic", "cyclic")])
def test_short_soak(cell, name):
    r = run_point(workdir(f"soak.{cell}.{name}"), name, STEPS, 1, lmp_executable(), cell=cell)
    assert r["complete"] and r["finite"] and not r["lost"], r
    assert r["melt_in_range"] and r["dump_finite"] and r["heat_bounded"], r
    assert r["temp_min_minus_theta0"] >= -1e-12, r
    g = r["ledger"]
    assert g["power_min"] >= 0.0 and g["temp_min"] >= g["theta0"] - 1e-12, g
    assert g["work"] > 0 and abs(g["mismatch"]) < 0.10, g
