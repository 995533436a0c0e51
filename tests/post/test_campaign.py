"""meltable_post.drivers.campaign: a sweep's finished points published as small files
(summary, events, params, a thinned series) from which `sweep collect`
redraws the tables and figures alone; the paper's Fig. 3b times of a cycle.
tests/post/fake_lmp.py stands in for lmp_meltable."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from meltable_post.drivers.campaign import MAX_SERIES_ROWS, cycle_times, read_series_csv
from meltable_post.analysis.regime import read_series

HERE = Path(__file__).resolve().parent
POST = HERE.parents[1] / "post"
FAKE = HERE / "fake_lmp.py"
ENV = dict(os.environ, PYTHONPATH=str(POST))


def cli(*args):
    return subprocess.run([sys.executable, "-m", "meltable_post.sweep", *args], capture_output=True, text=True,
                          env=ENV, timeout=180)


def test_published_points_redraw_the_tables_without_the_sweep(tmp_path):
    sw, pub, tables = tmp_path / "sw", tmp_path / "pub", tmp_path / "tables"
    p = cli("run", "--G", "1", "--M", "0.5", "0.05", "--h-over-delta", "0.1", "--out", str(sw), "--lmp", str(FAKE),
            "--mpirun", "none", "--nsteps", "4000", "--thermo-every", "1", "--restart-every", "1000",
            "--cell", "walls")
    assert p.returncode == 0, p.stderr
    p = cli("publish", str(sw), str(pub))
    assert p.returncode == 0 and "published 2 points" in p.stdout, p.stderr
    assert "published 0 points" in cli("publish", str(sw), str(pub)).stdout        # nothing new
    point = "G1_M0.5_r0.1"
    assert sorted(f.name for f in (pub / point).iterdir()) == ["events.csv", "params.json", "series.csv",
                                                                "summary.json"]
    full = read_series(sorted((sw / point).glob("log.cell")))
    thin = read_series_csv(pub / point / "series.csv")
    n = len(full["step"])
    assert n == 4001 and len(thin["tau_over_sigma"]) <= MAX_SERIES_ROWS
    stride = int(np.ceil(n / MAX_SERIES_ROWS))
    rows = np.unique(np.append(np.arange(0, n, stride), n - 1))
    np.testing.assert_allclose(thin["tau_over_sigma"], full["tau_over_sigma"][rows], rtol=1e-5, atol=1e-9)
    vd = json.loads((sw / point / "params.json").read_text())["deck_variables"]["vd"]
    np.testing.assert_allclose(thin["t_over_t_gamma"], full["time"][rows] * vd / full["gap"][0], rtol=1e-5)
    # the fake prints "Loop time of 1.0 on 1 procs" once per run
    assert json.loads((pub / point / "summary.json").read_text())["core_s"] == 1.0

    p = cli("collect", str(sw), "--tables", str(tmp_path / "from_sweep"))
    assert p.returncode == 0, p.stderr
    shutil.rmtree(sw)
    p = cli("collect", str(pub), "--tables", str(tables), "--figures", str(tmp_path / "figures"))
    assert p.returncode == 0, p.stderr
    assert "h/Delta = 0.1: 2 runs;" in p.stdout and "0.00 core-hours" in p.stdout
    table = (tables / "phase_diagram_h0.1.csv").read_text().splitlines()
    assert table == (tmp_path / "from_sweep" / "phase_diagram_h0.1.csv").read_text().splitlines()
    header = table[0].split(",")
    assert len(table) == 3 and "cell" in header and "core_s" in header
    assert table[1].split(",")[header.index("cell")] == "walls"
    for png in ("phase_diagram.png", "typical_runs.png"):
        assert (tmp_path / "figures" / png).stat().st_size > 10000 and not (pub / png).exists()


def test_killed_run_costs_only_the_runs_that_finished(tmp_path):
    sw = tmp_path / "sw"
    args = ("run", "--G", "1", "--M", "0.05", "--out", str(sw), "--lmp", str(FAKE), "--mpirun", "none",
            "--nsteps", "2000", "--thermo-every", "1", "--restart-every", "500", "--cell", "walls")
    env = {"FAKE_LMP_DIE_POINT": "G1_M0.05_r0.1", "FAKE_LMP_DIE_AT_STEP": "1200"}
    ENV.update(env)
    try:
        assert cli(*args).returncode != 0
        assert cli(*args).returncode == 0
    finally:
        for k in env:
            ENV.pop(k)
    s = json.loads((sw / "G1_M0.05_r0.1" / "summary.json").read_text())
    assert s["logs"] == ["log.cell", "log.resume1"] and s["core_s"] == 1.0


def series(t, theta):
    return {"t_over_t_gamma": np.asarray(t, float), "theta_hat": np.asarray(theta, float)}


def test_cycle_times_of_a_constructed_cycle():
    """Slip 2 (the first that melts and has a next slip) from 10 to 12 t_gamma, the next at
    25: theta_hat crosses 1 at 10.5, so t_theta_m = 0.5; t_c = G/M t_gamma."""
    t = np.arange(0, 40, 0.25)
    theta = np.where((t >= 10.5) & (t < 13), 1.2, 0.1)
    events = [{"event": "1", "melts": "False", "t_start_t_gamma": "2", "t_end_t_gamma": "3"},
              {"event": "2", "melts": "True", "t_start_t_gamma": "10", "t_end_t_gamma": "12"},
              {"event": "3", "melts": "True", "t_start_t_gamma": "25", "t_end_t_gamma": "26"}]
    c = cycle_times(events, series(t, theta), G=2.0, M=0.5)
    assert c["event"] == 2 and c["t_slip"] == 2.0 and c["t_stick"] == 13.0 and c["t_c"] == 4.0
    assert c["t_theta_m"] == 0.5
    # theta_hat below 1 throughout: the time of its largest value in the slip and stick
    theta2 = np.where(t == 11.0, 0.8, 0.1)
    assert cycle_times(events, series(t, theta2), 2.0, 0.5)["t_theta_m"] == 1.0
    # no melting slip with a next one
    assert cycle_times(events[:2], series(t, theta), 2.0, 0.5) is None
    # the first slip only where no later one will do
    first = [dict(events[1], event="1"), dict(events[2], event="2", melts="False"), dict(events[2], event="3")]
    assert cycle_times(first, series(t, theta), 2.0, 0.5)["event"] == 1
    later = [dict(events[1], event="1"), dict(events[1], event="2"), dict(events[2], event="3")]
    assert cycle_times(later, series(t, theta), 2.0, 0.5)["event"] == 2
