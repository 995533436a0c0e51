"""The paper's periodic shear cell end to end (docs/shear-cell.md,
"Periodic cell"): meltable_post.drivers.packing.periodic_cell, compressed by
examples/shear_cell/in.prepare_periodic, then sheared by
examples/shear_cell/in.shear_cell -var periodic 1 with the helper's
`--cell periodic` variables at the cyclic point, for a short loading.

- preparation: the servo holds sigma_yy = sigma (to 5e-3 at rest);
- loading: no atom lost, the height within 2 % of the prepared one, the
  drive's stretch the driver's travel less the top's (x_D - X), and the
  grains' shear stress building with it (stick);
- heat: the faces ask heat and fix melt/layer takes no more than they ask;
- the same run on 1 and 2 ranks (to 1e-8 over 4,000 steps).
"""
import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING
from meltable_post.drivers.params import deck_variables, periodic_cell_params, shear_cell_params
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import prepare_periodic_cell, run_deck

CELL = REPO / "examples" / "shear_cell" / "in.shear_cell"
WALL, HEAT = WALL_SHEAR_SPRING.of("wall"), MELT_LAYER.of("heat")
PREP = dict(nsqueeze=4000, ncompress=12000, nrelax=8000)


@pytest.fixture(scope="module")
def prepared():
    wd = workdir("periodic_shear_cell/prepare")
    geo = prepare_periodic_cell(wd, seed=3, variables=PREP)
    return wd, geo


def shear(prepared, nranks, nsteps, thermo_every, name="shear", restart_every=0, **extra):
    """The cyclic point's run (last thermo block, parameters, folder);
    extra: deck variables over the helper's."""
    src, geo = prepared
    wd = workdir(f"periodic_shear_cell/{name}.{nranks}.{nsteps}")
    (wd / "prepared.data").write_bytes((src / "prepared.data").read_bytes())
    p = shear_cell_params(1.0, 0.5, 0.1, h=geo["h"], dt_fraction=0.05, bond_strength_fraction=0.01)
    p.update(periodic_cell_params(geo["h"], geo["area"], p["E"], p["sigma"]))
    (wd / "params.in").write_text(deck_variables(p, nsteps, thermo_every, nsteps))
    blocks, _, _ = run_deck(CELL, nranks, wd, dict({"data": "prepared.data", "params": "params.in", "out": "cell",
                                                    "restart_every": restart_every}, **extra), timeout=600)
    return blocks[-1], p, wd


def test_preparation_holds_sigma(prepared):
    _, geo = prepared
    assert geo["n_gouge"] == 495
    assert abs(geo["sigma_yy"] - 1.0) < 5e-3
    assert 5.5 < geo["h"] < 7.5


def test_loading_sticks_and_books_heat(prepared):
    b, p, _ = shear(prepared, 1, 20000, 1000)
    h0 = prepared[1]["h"]
    assert np.all(b["Atoms"] == 495)
    assert np.max(np.abs(b[WALL("gap")] / h0 - 1)) < 0.02
    stretch = b[WALL("driver_x")] - b[WALL("wall_x")]
    assert np.all(stretch[1:] > 0) and stretch[-1] > 0.5 * p["vd"] * b["Time"][-1]
    assert b[WALL("tau")][-1] > 0.5 * p["kd"] * stretch[-1]    # the gouge carries the spring's load
    asked, taken = b[WALL("heat_lost")][-1], b[HEAT("heat_removed")][-1]
    assert asked > 0 and 0 < taken <= asked * (1 + 1e-12)


def test_same_on_1_and_2_ranks(prepared):
    one, _, _ = shear(prepared, 1, 4000, 500)
    two, _, _ = shear(prepared, 2, 4000, 500)
    for name in ("tau", "wall_x", "gap", "heat_lost"):
        a, b = one[WALL(name)], two[WALL(name)]
        assert np.allclose(a, b, rtol=1e-8, atol=1e-12 * max(1.0, float(np.max(np.abs(a))))), name


FAST = dict(kd=1.0, vd=2.0)       # a stiff spring and a fast driver: the top slides, the box flips


def resume_flips(src, nranks, name, **extra):
    """The flips run resumed from its restart file at step 2000 on nranks: (last thermo block, folder)."""
    wd = workdir(f"periodic_shear_cell/{name}")
    for f in ("prepared.data", "params.in", "cell.restart.2000"):
        (wd / f).write_bytes((src / f).read_bytes())
    blocks, _, _ = run_deck(CELL, nranks, wd, {"data": "prepared.data", "params": "params.in", "out": "cell",
                                               "restart_every": 2000, "resume": 1, **FAST,
                                               "restart_file": "cell.restart.2000", **extra}, timeout=600)
    return blocks[-1], wd


def row_difference(a, b, step=None):
    """The largest difference of two thermo blocks' rows at `step` (default: their last
    rows), each column over its scale (its largest magnitude in a), and the column."""
    ka, kb = (-1, -1) if step is None else (int(np.flatnonzero(a["Step"] == step)[0]),
                                            int(np.flatnonzero(b["Step"] == step)[0]))
    out = {col: abs(b[col][kb] - a[col][ka]) / (np.abs(a[col]).max() or 1.)
           for col in a if col not in ("Time", "v_t_norm")}
    worst = max(out, key=out.get)
    return out[worst], worst


@pytest.mark.parametrize("nranks", [1, 2])
def test_restart_of_the_full_cell_across_flips(prepared, nranks):
    """A stiff spring and a fast driver (kd 1, v_D 2) make the top slide, so
    the box flips before the restart at step 2000 and again after it.  The
    run resumed from that restart file (-var resume 1) on the same rank
    count ends with the thermo row of the run left alone: bit for bit on 1
    rank; on 2, where read_restart hands the ranks their grains in another
    order and the sums over them round differently, to 1e-10 of each
    column's scale.  The flipped box, the tilt, the top's state and every
    grain's state are carried."""
    whole, _, src = shear(prepared, nranks, 4000, 250, name="flips", restart_every=2000, **FAST)
    flips = whole[WALL("flips")]
    half = int(np.searchsorted(whole["Step"], 2000))
    assert flips[half] >= 1 and flips[-1] > flips[half], flips
    resumed, _ = resume_flips(src, nranks, f"flips_resumed.{nranks}")
    assert resumed["Step"][-1] == whole["Step"][-1] == 4000
    if nranks == 1:
        for col in whole:
            if col not in ("Time", "v_t_norm"):
                assert resumed[col][-1] == whole[col][-1], col
    else:
        diff, col = row_difference(whole, resumed)
        print(f"written and read on 2 ranks: the last rows differ by {diff:.2g} ({col})")
        assert diff < 1e-10, (col, diff)


# steps after the restart over which the rank layout's round-off stays below 1e-10: the fast
# slide amplifies it about 1e4 times per 100 steps (measured from 1e-15: 4e-13 after 200
# steps, 3e-3 after 500), so later rows compare the slide's chaos, not the restart
HORIZON = 150


def test_restart_of_the_full_cell_read_on_other_rank_counts(prepared):
    """The flips run's restart file, written on 1 rank, read on 2 and 4: the
    first row after the read (step 2000) equals the 1-rank run's to 1e-12 of
    each column's scale (the top, the box, the stresses, the heat and melt
    ledger: nothing is lost), and the rows of the next HORIZON steps to
    1e-10 (only the rank layout's round-off differs)."""
    end = 2000 + HORIZON
    whole, _, src = shear(prepared, 1, end, 10, name="flips_thermo10", restart_every=2000, **FAST)
    assert whole[WALL("flips")][int(np.searchsorted(whole["Step"], 2000))] >= 1
    for n in (2, 4):
        resumed, _ = resume_flips(src, n, f"flips_read_on.{n}", thermo_every=10, nsteps=end)
        assert resumed["Step"][0] == 2000 and resumed["Step"][-1] == end
        first, col = row_difference(whole, resumed, 2000)
        assert first < 1e-12, (n, col, first)
        later = max(row_difference(whole, resumed, k) for k in range(2010, 2000 + HORIZON + 1, 10))
        print(f"read on {n} ranks: step 2000 rows differ by {first:.2g} ({col}), "
              f"the next {HORIZON} steps' by at most {later[0]:.2g} ({later[1]})")
        assert later[0] < 1e-10, (n, later)


def test_1_2_and_4_ranks_agree_grain_by_grain(prepared):
    """The cyclic point's first 1,000 steps on 1, 2 and 4 ranks: every grain's
    position and velocity agree to 1e-10 (in d and d per time unit)."""
    from meltable_post.readers.dump import read_last
    last = {}
    for n in (1, 2, 4):
        _, _, wd = shear(prepared, n, 1000, 100, name="ranks")
        last[n] = read_last(wd / "cell.grains")
        assert last[n].step == 1000
    for n in (2, 4):
        for cols in (("x", "y", "z"), ("vx", "vy", "vz")):
            diff = np.abs(last[n].cols(*cols) - last[1].cols(*cols)).max()
            assert diff < 1e-10, (n, cols, diff)
