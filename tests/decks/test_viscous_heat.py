"""fix melt/layer output 20, the melt drag's heat (docs/fix_melt_layer.md),
against its closed form: two grains whose melt shells overlap and whose
cores do not (delta = 0.03 < D_1 + D_2 = 0.04), one sliding past the other
at a constant v_t (no integration), dissipate zeta v_t^2 per unit time
with zeta = 6 pi eta R*, and nothing else (no friction on a melt-involved
contact, no solid damping without solid overlap).  A dry pair sliding the
same way (friction and dashpot) adds to output 6 and not to output 20.  On
1 and 2 ranks (each pair straddles the rank boundary), so the share of a
pair across two ranks is counted once."""
import math

import pytest

from lmprun import workdir
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.drivers.packing import Grain
from thermal import run_thermal

HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.thermal
R, DELTA, D, VT, ETA, DT, N = 0.5, 0.03, 0.02, 0.4, 0.7, 1.0e-4, 200


@pytest.mark.parametrize("nranks", [1, 2])
def test_viscous_heat_is_the_melt_drag(nranks):
    wd = workdir(f"viscous_heat.{nranks}")
    x = R - 0.5 * DELTA
    grains = [Grain(1, 2 * R, 1.0, -x, 0.0, 0.0), Grain(1, 2 * R, 1.0, x, 0.0, 0.0),       # molten pair
              Grain(1, 2 * R, 1.0, -x, 0.0, 3.0), Grain(1, 2 * R, 1.0, x, 0.0, 3.0)]       # dry pair
    vel = [(0, 0, 0, 0, 0, 0), (0, VT, 0, 0, 0, 0)] * 2
    init = [f"set atom {k} property/atom meltThickness {D!r}" for k in (1, 2)]
    blocks, _ = run_thermal(wd, grains, nranks, init, ((-1.5, 1.5), (-1.5, 1.5), (-1.5, 4.5)),
                            velocities=vel, k=0.0, cp=1.0, theta_m=1.0, theta0=0.5, dt=DT, nsteps=N,
                            every=N, eta=ETA)
    b = blocks[-1]
    zeta = 6 * math.pi * ETA * R / 2                      # R* = R/2
    expected = N * DT * zeta * VT**2
    assert b[HEAT("viscous_heat")][-1] == pytest.approx(expected, rel=1e-12)
    assert b[HEAT("heat_generated")][-1] > expected * (1 + 1e-3)   # the dry pair's heat is not viscous
