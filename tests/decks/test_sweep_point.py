"""One short point of meltable_post.sweep with lmp_meltable on 1 rank, in
the periodic cell (the default) and the walled one: the point is prepared,
run and summarised; a second sweep killed half way and run again continues
from its restart file and gives the same thermo, row for row, as the
uninterrupted one (restart continuity of the sweep's continuation deck,
examples/shear_cell/in.shear_cell + read_restart)."""
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from lmprun import kill_session, workdir
from meltable_post.base.launch import REPO, lmp_executable, mpi_env
from meltable_post.analysis.regime import COLUMNS, read_series

NSTEPS, RESTART_EVERY = 12000, 3000
POINT = "G1_M0.5_r0.1"


def sweep_cmd(out, cell, *extra):
    mpiexec = os.environ.get("MELTABLE_MPIEXEC") or "mpirun"
    return [sys.executable, "-m", "meltable_post.sweep", "run", "--G", "1", "--M", "0.5", "--h-over-delta", "0.1",
            "--size", "quick", "--np", "1", "--nsteps", str(NSTEPS), "--thermo-every", "500",
            "--restart-every", str(RESTART_EVERY), "--lmp", lmp_executable(), "--mpirun", f"{mpiexec} -np {{np}}",
            "--cell", cell, "--out", str(out), *extra]


def env():
    return dict(mpi_env(), PYTHONPATH=str(REPO / "post"))


@pytest.mark.parametrize("cell", ["periodic", "walls"])
def test_sweep_point_runs_and_continues_after_a_kill(cell):
    wd = workdir(f"sweep_point.{cell}")
    a = subprocess.run(sweep_cmd(wd / "A", cell), env=env(), capture_output=True, text=True, timeout=300)
    assert a.returncode == 0, a.stdout + a.stderr
    assert f"{POINT}: done" in a.stdout
    s = json.loads((wd / "A" / POINT / "summary.json").read_text())
    assert s["status"] == "ok" and s["last_step"] == NSTEPS and s["predicted_regime"] == "cyclic"
    assert s["cell"] == cell and s["lost_atoms"] == 0
    assert s["regime"] in ("non_melting", "cyclic", "intermediate", "fully_melting", "undetermined")

    prepared = wd / "A" / ("packing_quick" if cell == "walls" else f"packing_{cell}_quick") / "prepared.data"
    b = subprocess.Popen(sweep_cmd(wd / "B", cell, "--prepared", str(prepared)), env=env(), stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, start_new_session=True)
    point = wd / "B" / POINT
    deadline = time.time() + 120
    while not (point / f"cell.restart.{2 * RESTART_EVERY}").exists():    # then the one before it is complete
        assert b.poll() is None and time.time() < deadline, "the run ended before it could be killed"
        time.sleep(0.005)
    kill_session(b.pid)          # the sweep, the launcher and the rank (start_new_session: sid = b.pid)
    b.wait()
    assert not (point / "summary.json").exists()

    c = subprocess.run(sweep_cmd(wd / "B", cell, "--prepared", str(prepared)), env=env(), capture_output=True, text=True,
                       timeout=300)
    assert c.returncode == 0, c.stdout + c.stderr
    # from a restart before the end: the kill comes once the second exists, but on a busy machine (ctest -j,
    # the test's own process waiting for a core) the run may have completed the third before the kill lands
    assert any(f"resumed from step {k * RESTART_EVERY}" in c.stdout for k in (1, 2, 3)), c.stdout
    sb = json.loads((point / "summary.json").read_text())
    assert sb["logs"][:2] == ["log.cell", "log.resume1"] and sb["last_step"] == NSTEPS
    ta = read_series([wd / "A" / POINT / "log.cell"])
    tb = read_series([point / f for f in sb["logs"]])
    for name in COLUMNS:
        if name == "time":        # step * dt, summed from the restart's step on: equal to rounding
            np.testing.assert_allclose(ta[name], tb[name], rtol=1e-13, atol=0, err_msg=name)
        else:
            np.testing.assert_array_equal(ta[name], tb[name], err_msg=name)
    assert s["events"] == sb["events"] and s["regime"] == sb["regime"]
    # the kept restart file carries the checksum LIGGGHTS wrote after it, and it matches
    from meltable_post.drivers.sweep_points import restart_files, restart_problem
    kept = restart_files(point)
    assert len(kept) == 1 and (point / f"{kept[0][1].name}.sha256").is_file() and restart_problem(kept[0][1]) is None
