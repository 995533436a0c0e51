"""The quick example (examples/quick, README's main command) with the paper
preset in the paper's periodic cell (docs/shear-cell.md) cycles: stick-slip
with melting in every slip, re-freezing between slips, and slips that begin
by crushing the welds of the last stick (docs/model.md section 8, cyclic
regime), on 2 ranks (rank-count invariance is tested on shorter decks).

Slip events are detected by meltable_post.analysis.events.find_events: maximal
intervals where the top moves faster than 3 v_D, counted when the drop of
the drive stress K_D (x_D - x_w) across the interval exceeds 3 times the
granular noise.  Required, in the example's own run length:
- at least 3 slip events, each with a stress drop above the noise, a slip of
  more than a grain diameter and a peak top speed above 3 v_D;
- melt in each slip (the melt fraction exceeds 1 % between its start and the
  next slip);
- between consecutive slips the melt fraction back below 1 % (refrozen);
- after each slip, as the melt freezes, bonds form;
- at least 2 slips begin welded: at the stress peak of the stick before
  the slip (the largest drive stress since the last slip ended) the largest
  cluster of bonded grains (compute cluster/bond) has at least 10 grains;
- the periodic cell keeps every grain, and its height stays above 0.6 of
  the prepared one (melt keeps its volume).
"""
import subprocess

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.outputs import CLUSTER_BOND
from meltable_post.readers.paramfile import read_params
from meltable_post.readers.series import HEAT, WALL, series
from meltable_post.plots.plot_cell import slip_events
from meltable_post.base.launch import REPO, lmp_executable, mpi_env

SETTINGS = REPO / "examples" / "quick" / "settings.sh"
CLUSTERS = CLUSTER_BOND.of("cl")         # compute cluster/bond of in.shear_cell
NRANKS = 2


def quick_nsteps() -> int:
    for line in SETTINGS.read_text().splitlines():
        if line.startswith("QUICK_NSTEPS="):
            return int(line.split(":-")[1].rstrip("}"))
    raise AssertionError("QUICK_NSTEPS not in settings.sh")


@pytest.fixture(scope="module")
def run():
    wd = workdir(f"quick.{NRANKS}")
    env = dict(mpi_env(), MELTABLE_QUICK_OUT=str(wd), MELTABLE_LMP=lmp_executable(), PYTHONPATH=str(REPO / "post"))
    proc = subprocess.run(["bash", str(REPO / "examples" / "quick" / "run.sh"), str(NRANKS)],
                          env=env, capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    p = read_params(wd / "params.in")
    s = series(wd / "log.cell")
    events, noise = slip_events(s, p)
    assert (wd / "quick.png").stat().st_size > 10000
    return s, p, events, noise


def test_three_slip_events_above_noise(run):
    s, p, events, noise = run
    assert s["Step"][-1] == quick_nsteps()
    assert len(events) >= 3, [e.__dict__ for e in events]
    for e in events:
        assert e.stress_drop > 3 * noise
        assert e.slip > 1.0                       # more than a grain diameter
        assert e.peak_velocity > 3 * p["vd"]


def test_every_slip_melts(run):
    s, _, events, _ = run
    melt = s[HEAT("melt_fraction")]
    for k, e in enumerate(events):
        stop = events[k + 1].start if k + 1 < len(events) else len(melt)
        assert melt[e.start:stop].max() > 0.01, f"slip {k} at t = {e.t_start:g} melted {melt[e.start:stop].max():g}"


def test_refreezes_between_slips(run):
    s, _, events, _ = run
    melt = s[HEAT("melt_fraction")]
    for k in range(len(events) - 1):
        stick = slice(events[k].end, events[k + 1].start + 1)
        assert melt[stick].min() < 0.01, f"melt never froze between slips {k} and {k + 1}"


def test_slips_begin_by_crushing_welds(run):
    s, _, events, _ = run
    bonds, largest, formed = s[HEAT("bonds")], s[CLUSTERS("largest")], s[HEAT("bonds_formed")]
    tau = s[WALL("tau")]
    welded = 0
    for k, e in enumerate(events):
        stop = events[k + 1].start if k + 1 < len(events) else len(bonds)
        assert formed[stop - 1] > formed[e.start], f"no bond formed after slip {k}"
        stick_start = events[k - 1].end if k else 0
        peak = stick_start + int(np.argmax(tau[stick_start:e.start + 1]))
        welded += largest[peak] >= 10
    assert welded >= 2, [(e.t_start, e.start) for e in events]


def test_the_periodic_cell_holds(run):
    s, _, _, _ = run
    assert np.all(s["Atoms"] == s["Atoms"][0])
    gap = s[WALL("gap")]
    assert gap.min() > 0.6 * gap[0]
