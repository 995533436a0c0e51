"""Stock LIGGGHTS shear cell (gran model hertz tangential history) on 1 and 2
MPI ranks: lmp_meltable must be a working LIGGGHTS, and its MPI decomposition
must not change the physics.

Oracles:
- before chaos amplifies round-off (the first 5,000 steps) the two runs agree
  to 1e-9 of each quantity's scale: a decomposition bug (missing ghost, wrong
  force on a boundary pair) shows up at O(1) within a few steps;
- over the whole run the mean shear stress, normal stress and kinetic energy
  agree within 4 standard errors (block averages of the 1-rank series);
- the load control works: the mean normal stress on the top wall is sigma
  within 2 %, and the sheared gouge shows a frictional shear stress.
"""

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck

SIGMA = 1.0
NSHEAR = 20000
THERMO_EVERY = 100


@pytest.fixture(scope="module")
def runs():
    wd = workdir("stock_shear")
    geo, common = prepare_shear_cell(wd, seed=1, variables={"sigma": SIGMA})
    out = {}
    for n in (1, 2):
        blocks, _, _ = run_deck(STOCK_SHEAR / "in.shear", n, wd,
                                dict(common, data="prepared.data", nshear=NSHEAR,
                                     thermo_every=THERMO_EVERY), log=f"log.shear.{n}")
        out[n] = blocks[-1]
    return out


def block_standard_error(x, nblocks=10):
    blocks = np.array_split(np.asarray(x), nblocks)
    means = np.array([b.mean() for b in blocks])
    return means.std(ddof=1) / np.sqrt(nblocks)


COLUMNS = ("ke_gouge", "tau", "sig_yy")


def test_same_rows(runs):
    a, b = runs[1], runs[2]
    assert a.nrows == b.nrows == NSHEAR // THERMO_EVERY + 1
    np.testing.assert_array_equal(a["Step"], b["Step"])


@pytest.mark.parametrize("col", COLUMNS)
def test_identical_before_chaos(runs, col):
    a, b = runs[1], runs[2]
    early = a["Step"] - a["Step"][0] <= 5000
    scale = np.abs(a[col][early]).max()
    assert scale > 0
    diff = np.abs(a[col][early] - b[col][early]).max()
    assert diff <= 1e-9 * scale, f"{col}: 1 vs 2 ranks differ by {diff:g} (scale {scale:g})"


@pytest.mark.parametrize("col", COLUMNS)
def test_same_statistics(runs, col):
    # skip the first 10 % (start-up of the shear)
    a, b = (runs[n][col][len(runs[n][col]) // 10:] for n in (1, 2))
    se = block_standard_error(a)
    assert abs(a.mean() - b.mean()) <= 4 * se + 1e-12, \
        f"{col}: mean {a.mean():g} (1 rank) vs {b.mean():g} (2 ranks), standard error {se:g}"
    assert abs(a.std() - b.std()) <= 0.1 * a.std()


def test_load_control_and_friction(runs):
    r = runs[1]
    sig = r["sig_yy"][len(r["sig_yy"]) // 10:]
    tau = r["tau"][len(r["tau"]) // 10:]
    assert abs(sig.mean() - SIGMA) <= 0.02 * SIGMA
    # a dense frictional gouge (grain mu = 0.5) has a bulk friction well
    # above zero and below the grain friction
    assert 0.1 < tau.mean() / sig.mean() < 0.5
    # the wall moves at the imposed velocity: x displacement = vshear * time
    assert r["x_top"][-1] - r["x_top"][0] == pytest.approx(0.1 * NSHEAR * 5e-4, rel=1e-9)
