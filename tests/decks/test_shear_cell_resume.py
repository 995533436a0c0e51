"""A killed run of examples/shear_cell/in.shear_cell, resumed with
`-var resume 1`, ends in the state of the same run left alone (1 rank).

Run A goes uninterrupted: the deck's default restart_every (a quarter of
nsteps) splits it into 4 chunks, each ending with A.restart.<step>.  Run B,
the same deck, is killed with SIGKILL once its first restart file is
written and its log has gone past it; then `-var resume 1` continues B from
its newest restart file (B.restart.*) to the same final step, appending to
B.grains.  The oracle is run A: the final grains (positions, velocities,
temperature, melt thickness, read by column name) must be equal bit for bit,
and so must every thermo column of B's joined logs (`time`, summed again
from the restart's step by reset_timestep, to rounding)."""
import subprocess
import time

import numpy as np

from meltable_post.readers.dump import read_dump
from meltable_post.readers.logfile import join_blocks, read_thermo
from meltable_post.base.launch import launcher, lmp_executable, mpi_env
from lmprun import kill_session
from shear_cell import DECK, HEAT, prepare, run_cell, write_params

NSTEPS, THERMO = 16000, 100
RESTART = NSTEPS // 4                 # the deck's default: nsteps/4, a multiple of thermo_every
STATE = ("x", "y", "z", "vx", "vy", "vz", "f_Temp", "f_meltThickness")


def restart_steps(wd, out):
    return sorted(int(f.name.rsplit(".", 1)[1]) for f in wd.glob(f"{out}.restart.*"))


def logged_steps(log):
    blocks = read_thermo(str(log)) if log.exists() else []
    return join_blocks(blocks).get("Step", np.empty(0))


def test_killed_run_resumes_to_the_same_state():
    wd, _ = prepare("shear_cell_resume")
    # theta_m low enough that grains melt (and freeze, and bond) within the run
    write_params(wd / "params.in", {"dt": 5e-4, "theta_m": 0.02}, NSTEPS, THERMO, NSTEPS,
                 G=1.0, M=0.8, h_over_delta=0.3)
    blocks_a, _, _ = run_cell(wd, 1, log="log.A", out="A", restart_every=None)
    assert restart_steps(wd, "A") == [RESTART, 2 * RESTART, 3 * RESTART, NSTEPS]

    cmd = launcher(1, fixed_ok=False) + [lmp_executable(), "-in", str(DECK), "-log", "log.B", "-echo", "none",
                                         "-screen", "none", "-var", "data", "prepared.data",
                                         "-var", "params", "params.in", "-var", "out", "B"]
    b = subprocess.Popen(cmd, cwd=wd, env=mpi_env(), stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                         start_new_session=True)
    deadline = time.time() + 120
    # the restart file at RESTART is complete once the log has a row after it (thermo_modify flush yes)
    while not (restart_steps(wd, "B") and logged_steps(wd / "log.B")[-1:].tolist() > [RESTART]):
        assert b.poll() is None and time.time() < deadline, "run B ended before it could be killed"
        time.sleep(0.01)
    kill_session(b.pid)                    # the launcher and its ranks (start_new_session: sid = b.pid)
    b.wait()
    killed_at = int(logged_steps(wd / "log.B")[-1])
    assert restart_steps(wd, "B") == [RESTART], "killed too late: a second restart file was begun"
    assert RESTART < killed_at < 2 * RESTART

    blocks_r, _, _ = run_cell(wd, 1, log="log.B.resume", out="B", restart_every=None, resume=1, data=None)
    assert blocks_r[0]["Step"][0] == RESTART                  # from the newest restart file
    assert blocks_r[-1]["Step"][-1] == NSTEPS
    assert restart_steps(wd, "B") == restart_steps(wd, "A")

    snaps_a, snaps_b = read_dump(wd / "A.grains"), read_dump(wd / "B.grains")
    assert [s.step for s in snaps_a] == [0, NSTEPS]
    assert [s.step for s in snaps_b] == [0, NSTEPS]           # the killed run's first, then the resumed run's
    a, bb = snaps_a[-1], snaps_b[-1]
    assert np.abs(a["x"] - snaps_a[0]["x"]).max() > 1.0        # the grains moved
    ta = join_blocks(blocks_a)
    assert ta[HEAT("melt_fraction")].max() > 0.0               # and melted
    for name in STATE:
        np.testing.assert_array_equal(a[name], bb[name], err_msg=name)
    np.testing.assert_array_equal(a.data, bb.data)

    tb = join_blocks(read_thermo(str(wd / "log.B")) + blocks_r)
    assert list(ta) == list(tb)
    np.testing.assert_array_equal(ta["Step"], np.arange(0, NSTEPS + 1, THERMO))
    for name in ta:
        if name == "Time":
            np.testing.assert_allclose(ta[name], tb[name], rtol=1e-13, atol=0, err_msg=name)
        else:
            np.testing.assert_array_equal(ta[name], tb[name], err_msg=name)
