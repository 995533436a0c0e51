"""The quick example (examples/quick, README's main command) shows stick-slip
with melting (docs/model.md section 8, cyclic regime), on 1 and 2 ranks.

Slip events are detected by meltable_post.events.find_events: maximal
intervals where the wall moves faster than 3 v_D, counted when the drop of
the drive stress K_D (x_D - x_w) across the interval exceeds 3 times the
granular noise (rms of the grains' shear stress on the wall about the drive
stress over the whole run).  Required: at least two such events in the
first 700,000 steps, melt during the slips (the melt fraction exceeds 1 %)
and re-freezing with welding between them (the melt fraction returns to 0
and bonds are present before the second slip).
"""
import subprocess

import pytest

from lmprun import workdir
from meltable_post.params import read_params
from meltable_post.plot_cell import HEAT, series, slip_events
from meltable_post.run import REPO, lmp_executable, mpi_env

NSTEPS = 700000


@pytest.fixture(scope="module", params=[1, 2])
def run(request):
    wd = workdir(f"quick.{request.param}")
    env = dict(mpi_env(), MELTABLE_QUICK_OUT=str(wd), QUICK_NSTEPS=str(NSTEPS), MELTABLE_LMP=lmp_executable(),
               PYTHONPATH=str(REPO / "post"))
    proc = subprocess.run(["bash", str(REPO / "examples" / "quick" / "run.sh"), str(request.param)],
                          env=env, capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    p = read_params(wd / "params.in")
    s = series(wd / "log.cell")
    events, noise = slip_events(s, p)
    assert (wd / "quick.png").stat().st_size > 10000
    return s, p, events, noise


def test_two_slip_events_above_noise(run):
    s, p, events, noise = run
    assert s["Step"][-1] == NSTEPS
    assert len(events) >= 2, [e.__dict__ for e in events]
    for e in events[:2]:
        assert e.stress_drop > 3 * noise
        assert e.slip > 1.0                       # more than a grain diameter
        assert e.peak_velocity > 3 * p["vd"]


def test_melting_in_slips_and_welding_between(run):
    s, _, events, _ = run
    first, second = events[0], events[1]
    melt, bonds = s[HEAT("melt_fraction")], s[HEAT("bonds")]
    assert melt[first.start:first.end + 1].max() > 0.01          # the first slip melts grains
    between = slice(first.end, second.start)
    assert melt[between].min() == 0.0                            # the melt froze back
    assert bonds[second.start] > 0                               # welded before the next slip
