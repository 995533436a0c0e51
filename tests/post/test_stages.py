"""meltable_post.plots.stages: which dump draws each of the four stages of a slip
(constructed events and melt series), the cluster sizes from the grains'
cluster ids, the offscreen rendering (PyVista), and bad input."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from meltable_post.readers.dump import Snapshot
from meltable_post.plots.stages import STAGES, StageError, cluster_sizes, pick_event, render, stage_steps

POST = Path(__file__).resolve().parents[2] / "post"


def ev(n, peak, start, end, melts=True, largest=0):
    return {"event": str(n), "peak_step": str(peak), "start_step": str(start), "end_step": str(end),
            "melts": str(melts), "largest_cluster_at_peak": str(largest)}


EVENTS = [ev(1, 900, 1000, 1200, largest=0), ev(2, 4800, 5000, 5400, largest=3),
          ev(3, 8800, 9000, 9400, largest=40), ev(4, 12800, 13000, 13300, largest=50)]


def test_pick_event_first_melting_slip_that_begins_welded():
    assert pick_event(EVENTS) == 2                       # event 3: the first with a cluster of >= 10
    assert pick_event(EVENTS, event=2) == 1
    with pytest.raises(StageError, match="no event 7"):
        pick_event(EVENTS, event=7)
    with pytest.raises(StageError, match="begins welded"):
        pick_event(EVENTS[:2])


def test_stage_steps_follow_the_slip():
    """Dumps every 200 steps; melt rises from the slip start (9000) to 0.8 at 9300 and falls
    linearly to 0 at 10300: stick halfway from 5400 to the peak 8800 (7100 -> the dump 7000 or
    7200, the nearer: 7000 and 7200 are equally near, argmin keeps the first), crushing at the
    start 9000, melting at the dump with the most melt (9400: 0.72; 9200 has 0.53),
    refreezing at the first dump with at most half of that, 0.36 (10000: 0.24; 9800 has 0.40)."""
    dumps = np.arange(0, 14000, 200)
    steps = np.arange(0, 14000, 10.0)
    melt = np.interp(steps, [0, 9000, 9300, 10300, 14000], [0, 0, 0.8, 0, 0])
    got = stage_steps(EVENTS, 2, dumps, steps, melt)
    assert got == {"stick": 7000, "crushing": 9000, "melting": 9400, "refreezing": 10000}


def test_stage_steps_refuse_dumps_that_miss_the_slip():
    with pytest.raises(StageError, match="crushing, melting, refreezing.*dump more often"):
        stage_steps(EVENTS, 2, [0, 5000, 8000], [0, 14000], [0, 0])


def test_cluster_sizes():
    ids = np.array([1, 1, 3, 1, 5, 5, 7])
    assert cluster_sizes(ids).tolist() == [3, 3, 1, 3, 2, 2, 1]


def snapshot(step, hot, clustered):
    rng = np.random.default_rng(step)
    n = 30
    xyz = np.column_stack([rng.uniform(0, 10, n), rng.uniform(0, 5, n), rng.uniform(0, 3, n)])
    temp = np.where(np.arange(n) < hot, 1.0, 0.0)
    cl = np.where(np.arange(n) < clustered, 1, np.arange(1, n + 1))
    data = np.column_stack([np.arange(1, n + 1), xyz, np.full(n, 0.5), temp, cl])
    return Snapshot(step, np.array([[0, 10], [0, 5], [0, 3]], float),
                    ("id", "x", "y", "z", "radius", "f_Temp", "c_cl"), data)


def test_render_draws_the_eight_pictures(tmp_path):
    snaps = {s: snapshot(k, hot=5 * k, clustered=10 - 3 * k) for k, s in enumerate(STAGES)}
    png = tmp_path / "stages.png"
    render(snaps, 0.0, 1.0, {s: s for s in STAGES}, png)
    from matplotlib.image import imread
    img = imread(png)
    assert img.shape[0] == 640 and img.shape[1] == 440 * len(STAGES)
    # hot grains (theta_hat 1: orange in inferno) in the top row's last picture, none in its first
    top = img[: img.shape[0] // 2, :, :3]
    w = img.shape[1] // len(STAGES)
    orange = (top[..., 0] > 0.7) & (top[..., 2] < 0.35)
    assert orange[:, :w].sum() == 0 and orange[:, 3 * w:].sum() > 500
    assert not list(tmp_path.glob("*.tmp.png"))


def test_cli_names_the_missing_file(tmp_path):
    p = subprocess.run([sys.executable, "-m", "meltable_post.plots.stages", str(tmp_path)], capture_output=True,
                       text=True, env=dict(os.environ, PYTHONPATH=str(POST)), timeout=60)
    assert p.returncode != 0 and "events.csv not found" in p.stderr and "Traceback" not in p.stderr
