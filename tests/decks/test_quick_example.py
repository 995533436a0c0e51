"""The quick example (examples/quick, README's main command) with the paper
preset (docs/shear-cell.md) cycles: stick-slip with melting in every slip
and re-freezing with welding between slips (docs/model.md section 8, cyclic
regime), on 2 ranks (rank-count invariance is tested on shorter decks).

Slip events are detected by meltable_post.events.find_events: maximal
intervals where the wall moves faster than 3 v_D, counted when the drop of
the drive stress K_D (x_D - x_w) across the interval exceeds 3 times the
granular noise.  Required, in the example's own run length:
- at least 3 slip events, each with a stress drop above the noise, a slip of
  more than a grain diameter and a peak wall speed above 3 v_D;
- melt in each slip (the melt fraction exceeds 1 % between its start and the
  next slip);
- between consecutive slips the melt fraction back below 1 % and the mean
  temperature below theta_0 + 0.3 dtheta_m;
- after each slip, as the melt freezes, bonds and welded clusters of at
  least 3 grains (compute cluster/bond).
With the preset's bond strength (1 % of the gouge's Young's modulus, about
the normal stress) the welds do not outlive the creep of the stick: a few
bonds remain when the next slip starts (docs/shear-cell.md), so slips here
do not begin by crushing welded clusters.
"""
import subprocess

import pytest

from lmprun import workdir
from meltable_post.outputs import CLUSTER_BOND
from meltable_post.params import read_params
from meltable_post.plot_cell import HEAT, series, slip_events
from meltable_post.run import REPO, lmp_executable, mpi_env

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


def test_freezes_and_cools_between_slips(run):
    s, p, events, _ = run
    melt = s[HEAT("melt_fraction")]
    theta_hat = (s[HEAT("mean_temp")] - p["theta0"]) / (p["theta_m"] - p["theta0"])
    for k in range(len(events) - 1):
        stick = slice(events[k].end, events[k + 1].start + 1)
        assert melt[stick].min() < 0.01, f"melt never froze between slips {k} and {k + 1}"
        assert theta_hat[stick].min() < 0.3, f"theta_bar stayed at {theta_hat[stick].min():g} between slips {k}, {k + 1}"


def test_welds_form_as_the_melt_freezes(run):
    s, _, events, _ = run
    bonds, largest = s[HEAT("bonds")], s[CLUSTERS("largest")]
    formed = s[HEAT("bonds_formed")]
    for k, e in enumerate(events):
        stop = events[k + 1].start if k + 1 < len(events) else len(bonds)
        after = slice(e.start, stop)
        assert formed[stop - 1] > formed[e.start], f"no bond formed after slip {k}"
        assert bonds[after].max() > 10, f"slip {k}: at most {bonds[after].max():g} bonds"
        assert largest[after].max() >= 3, f"slip {k}: largest cluster {largest[after].max():g}"
