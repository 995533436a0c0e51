"""meltable_post.sweep without LIGGGHTS: tests/post/fake_lmp.py stands in
for lmp_meltable (it follows the command line, the restart and read_restart
commands and writes a constructed cyclic series).  A finished point is
skipped, a killed one continues from its newest restart file (an unreadable
one is set aside), a run that stops on an ERROR is not retried, --slurm
writes a valid job-array script and runs nothing, collect writes the table
and the figures."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import synthetic
from meltable_post.analysis.regime import read_series
from meltable_post.drivers.params import shear_cell_params
from meltable_post.drivers.sweep_plan import DECK, DECK_RUN_MARK, resume_deck, restart_deck
from meltable_post.drivers.sweep_tables import by_majority

HERE = Path(__file__).resolve().parent
POST = HERE.parents[1] / "post"
FAKE = HERE / "fake_lmp.py"
NSTEPS = 2000


def sweep(out, *args, env=None, G=("1",), M=("0.5", "0.05"), cwd=None):
    cmd = [sys.executable, "-m", "meltable_post.sweep", "run", "--G", *G, "--M", *M, "--out", str(out),
           "--lmp", str(FAKE), "--mpirun", "none", "--nsteps", str(NSTEPS), "--thermo-every", "1",
           "--restart-every", "500", "--cell", "walls", *args]     # the fake writes no box
    e = dict(os.environ, PYTHONPATH=str(POST), FAKE_LMP_CALLS=str(Path(out).parent / "calls"), **(env or {}))
    return subprocess.run(cmd, capture_output=True, text=True, env=e, timeout=120, cwd=cwd)


def calls(tmp_path):
    f = tmp_path / "calls"
    return f.read_text().splitlines() if f.exists() else []


KILL = {"FAKE_LMP_DIE_POINT": "G1_M0.05_r0.1", "FAKE_LMP_DIE_AT_STEP": "1200"}


def test_resume_skips_finished_and_restarts_killed(tmp_path):
    out = tmp_path / "sw"
    p = sweep(out, "--jobs", "2", env=KILL)
    assert p.returncode != 0 and "did not finish: G1_M0.05_r0.1" in p.stderr
    done, killed = out / "G1_M0.5_r0.1", out / "G1_M0.05_r0.1"
    assert (done / "summary.json").exists() and not (killed / "summary.json").exists()
    assert "interrupted" in p.stdout and p.stdout.count("\n") == 3      # header + one line per point
    assert sorted(f.name for f in killed.glob("cell.restart.*")) == [
        "cell.restart.1000", "cell.restart.1000.sha256", "cell.restart.500", "cell.restart.500.sha256"]
    n_calls = len(calls(tmp_path))
    stamp = (done / "summary.json").stat().st_mtime_ns

    p = sweep(out, "--jobs", "2", env=KILL)
    assert p.returncode == 0, p.stderr
    assert re.search(r"G1_M0.5_r0.1: skipped", p.stdout)
    assert re.search(r"G1_M0.05_r0.1: done .*resumed from step 1000", p.stdout)
    assert "G1_M0.05_r0.1: resumes from step 1000 (cell.restart.1000)" in p.stdout
    new = calls(tmp_path)[n_calls:]
    assert new == ["G1_M0.05_r0.1 in.resume"]                       # nothing else ran
    assert (done / "summary.json").stat().st_mtime_ns == stamp
    s = json.loads((killed / "summary.json").read_text())
    assert s["logs"] == ["log.cell", "log.resume1"] and s["status"] == "ok"
    for key in ("G", "M", "h_over_delta", "regime", "predicted_regime", "events", "recurrence_t_gamma"):
        assert key in s
    assert (s["G"], s["M"], s["h_over_delta"]) == (1.0, 0.05, 0.1)
    # the joined series is the uninterrupted one, row for row
    series = read_series([killed / "log.cell", killed / "log.resume1"])
    kd = json.loads((killed / "params.json").read_text())["deck_variables"]["kd"]
    whole = synthetic.series("cyclic", NSTEPS + 1, kd)
    np.testing.assert_array_equal(series["step"], whole["Step"])
    np.testing.assert_array_equal(series["melt_fraction"], whole["heat[3]"])
    assert s["events"] == json.loads((done / "summary.json").read_text())["events"]
    assert sorted(f.name for f in killed.glob("cell.restart.*")) == [                 # older ones pruned
        "cell.restart.2000", "cell.restart.2000.sha256"]


def resumed_after(tmp_path, damage):
    """Kill the point G1_M0.05_r0.1 at step 1200 (restart files at 500 and 1000), apply
    damage(point folder), run the sweep again; returns (point folder, the second run)."""
    out = tmp_path / "sw"
    sweep(out, env=KILL, M=("0.05",))
    point = out / "G1_M0.05_r0.1"
    damage(point)
    p = sweep(out, env=KILL, M=("0.05",))
    assert p.returncode == 0, p.stderr
    assert "resumed from step 500" in p.stdout
    np.testing.assert_array_equal(read_series([point / "log.cell", point / "log.resume1"])["step"],
                                  np.arange(NSTEPS + 1))
    return point, p


def cut_in_half(point):
    newest = point / "cell.restart.1000"
    assert (point / "cell.restart.1000.sha256").read_text().split()[1] == "cell.restart.1000"
    newest.write_bytes(newest.read_bytes()[:2])


def drop_checksum_lines(point):
    """As a point made before the checksums, with its newest restart file unreadable."""
    for name in ("in.cell", "in.resume"):
        f = point / name
        f.write_text("\n".join(l for l in f.read_text().splitlines() if "sha256sum" not in l) + "\n")
    (point / "cell.restart.1000").write_text("half a file")


def test_cut_restart_is_refused_by_its_checksum_and_an_older_one_read(tmp_path):
    """The newest restart file cut to half: its checksum (written by the chunked run) no
    longer matches, so it is refused with its name and the reason, set aside with its
    checksum, and the point resumes from the one before; the run is whole."""
    point, p = resumed_after(tmp_path, cut_in_half)
    assert ("G1_M0.05_r0.1: cell.restart.1000 refused: its content differs from the checksum written "
            "with it (cell.restart.1000.sha256): cut short or corrupted") in p.stdout
    assert (point / "cell.restart.1000.bad").exists() and (point / "cell.restart.1000.sha256.bad").exists()


def test_restart_without_its_checksum_is_refused(tmp_path):
    """A kill while the restart file was written leaves it without its checksum: refused."""
    point, p = resumed_after(tmp_path, lambda point: (point / "cell.restart.1000.sha256").unlink())
    assert "cell.restart.1000 refused: it has no checksum: the run stopped while writing it" in p.stdout


def test_unreadable_restart_of_a_deck_without_checksums_falls_back(tmp_path):
    """A point made before the checksums (no sha256sum line in its in.cell) is not checked;
    LIGGGHTS's own restart error sets the file aside and an older one is read."""
    point, p = resumed_after(tmp_path, drop_checksum_lines)
    assert "refused" not in p.stdout and (point / "cell.restart.1000.bad").exists()


def test_resume_from_a_restart_the_log_reaches(tmp_path):
    out = tmp_path / "sw"
    sweep(out, env=KILL, M=("0.05",))
    point = out / "G1_M0.05_r0.1"
    log = (point / "log.cell").read_text().splitlines()
    (point / "log.cell").write_text("\n".join(log[:4 + 801]) + "\n")     # the log lost its rows after step 800
    p = sweep(out, env=KILL, M=("0.05",))
    assert p.returncode == 0, p.stderr
    assert "resumed from step 500" in p.stdout                           # not 1000: rows 801-999 would be missing
    np.testing.assert_array_equal(read_series([point / "log.cell", point / "log.resume1"])["step"],
                                  np.arange(NSTEPS + 1))


def test_relative_lmp_path_runs_in_every_point_folder(tmp_path):
    # each point runs in its own folder, so a path relative to where the sweep
    # started must still find the executable there
    out = tmp_path / "sw"
    p = sweep(out, "--lmp", "./fake_lmp.py", M=("0.5",), cwd=HERE)
    assert p.returncode == 0, p.stdout + p.stderr
    assert json.loads((out / "G1_M0.5_r0.1" / "summary.json").read_text())["status"] == "ok"
    assert calls(tmp_path)[-1] == "G1_M0.5_r0.1 in.cell"


def test_full_disk_stops_the_point_unsummarised_and_it_resumes_from_a_whole_restart(tmp_path):
    out = tmp_path / "sw"
    full = {"FAKE_LMP_FULL_DISK_POINT": "G1_M0.5_r0.1", "FAKE_LMP_FULL_DISK_AT_STEP": "1000"}
    p = sweep(out, env=full, M=("0.5",))
    point = out / "G1_M0.5_r0.1"
    assert p.returncode != 0 and not (point / "summary.json").exists()
    assert re.search(r"G1_M0.5_r0.1: stopped at step 1000: ERROR on proc 0: Cannot write restart file "
                     r"cell.restart.1000: the disk is full .*run again to continue", p.stdout), p.stdout
    p = sweep(out, env=full, M=("0.5",))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "cell.restart.1000 refused: it has no checksum" in p.stdout
    assert "resumes from step 500 (cell.restart.500)" in p.stdout
    s = json.loads((point / "summary.json").read_text())
    assert s["status"] == "ok" and s["error"] is None
    np.testing.assert_array_equal(read_series([point / f for f in s["logs"]])["step"], np.arange(NSTEPS + 1))


def test_error_run_is_summarised_not_retried(tmp_path):
    out = tmp_path / "sw"
    err = {"FAKE_LMP_ERROR_POINT": "G1_M0.5_r0.1", "FAKE_LMP_ERROR_AT_STEP": "1500"}
    p = sweep(out, env=err, M=("0.5",))
    assert p.returncode != 0
    s = json.loads((out / "G1_M0.5_r0.1" / "summary.json").read_text())
    assert s["status"] == "error" and "Lost atoms" in s["error"] and s["last_step"] == 1500
    p = sweep(out, env=err, M=("0.5",))
    assert p.returncode == 0 and "skipped" in p.stdout


def test_other_settings_in_the_same_folder_are_refused(tmp_path):
    out = tmp_path / "sw"
    sweep(out, M=("0.5",))
    p = sweep(out, "--set", "max_melt_depth=0.9", M=("0.5",))
    assert p.returncode != 0 and "Traceback" not in p.stderr and p.stderr.strip().count("\n") == 0
    assert "other settings (set)" in p.stderr


@pytest.mark.parametrize("args, words", [
    (["--set", "no_such_option=1"], ["--set", "allowed names", "max_melt_depth"]),
    (["--var", "no_such_var=1"], ["--var no_such_var", "not a deck variable"]),
    (["--jobs", "0"], ["--jobs must be >= 1"]),
    (["--np", "2"], ["--mpirun none runs one process"]),
    (["--replicas", "0"], ["--replicas must be 1 to 1000", "got 0"]),
])
def test_bad_input_one_line(tmp_path, args, words):
    p = sweep(tmp_path / "sw", *args, M=("0.5",))
    assert p.returncode != 0 and "Traceback" not in p.stderr, p.stderr
    assert p.stderr.strip().count("\n") == 0, p.stderr
    for w in words:
        assert w in p.stderr, p.stderr


def test_slurm_script_is_valid_and_nothing_runs(tmp_path):
    out = tmp_path / "sw"
    p = sweep(out, "--slurm", "--np", "4", "--slurm-option=--partition=compute", G=("0.1", "1", "10"))
    assert p.returncode == 0, p.stderr
    script = out / "sweep.slurm"
    text = script.read_text()
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0
    assert "#SBATCH --array=0-5" in text and "#SBATCH --ntasks=4" in text and "#SBATCH --partition=compute" in text
    assert "--mpirun srun" in text and "meltable_post.sweep point" in text
    names = re.search(r"points=\((.*)\)", text).group(1).split()
    assert sorted(names) == sorted(f"G{g}_M{m}_r0.1" for g in ("0.1", "1", "10") for m in ("0.5", "0.05"))
    assert all((out / n / "params.json").exists() for n in names)
    assert calls(tmp_path) == [] and not list(out.glob("*/log.cell"))
    # a task: the array index picks its point; run it as slurm would (srun replaced by the fake's 'none')
    env = dict(os.environ, PYTHONPATH=str(POST))
    q = subprocess.run([sys.executable, "-m", "meltable_post.sweep", "point", str(out / names[0]), "--lmp", str(FAKE),
                        "--mpirun", "none"], capture_output=True, text=True, env=env, timeout=120)
    assert q.returncode == 0, q.stderr
    assert (out / names[0] / "summary.json").exists()


def test_collect(tmp_path):
    out = tmp_path / "sw"
    assert sweep(out, "--jobs", "2", G=("1", "10")).returncode == 0
    env = dict(os.environ, PYTHONPATH=str(POST))
    p = subprocess.run([sys.executable, "-m", "meltable_post.sweep", "collect", str(out)], capture_output=True,
                       text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    rows = (out / "points.csv").read_text().splitlines()
    assert len(rows) == 5 and rows[0].startswith("point,G,M,h_over_delta,regime,predicted_regime")
    with h5py.File(out / "points.h5") as h5:
        g = h5["points"]
        assert list(g["G"][:]) == [1.0, 1.0, 10.0, 10.0]
        assert [x.decode() for x in g["regime"][:]] == ["cyclic"] * 4
        predicted = [x.decode() for x in g["predicted_regime"][:]]
    # G=1: M=0.05 C3 fails (0.05 < 0.1), M=0.5 cyclic; G=10: both fail C3
    assert predicted == ["fully_melting", "cyclic", "fully_melting", "fully_melting"]
    for png in ("phase_diagram.png", "typical_runs.png"):
        assert (out / png).stat().st_size > 10000


def test_collect_reanalyse_classifies_again_and_keeps_the_sweep_fields(tmp_path):
    out = tmp_path / "sw"
    assert sweep(out, M=("0.5",)).returncode == 0
    sj = out / "G1_M0.5_r0.1" / "summary.json"
    before = json.loads(sj.read_text())
    stale = dict(before, regime="stale", events=-1)       # as left by an older classifier
    sj.write_text(json.dumps(stale))
    env = dict(os.environ, PYTHONPATH=str(POST))
    p = subprocess.run([sys.executable, "-m", "meltable_post.sweep", "collect", str(out), "--reanalyse"],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "reanalysed 1 points" in p.stdout
    after = json.loads(sj.read_text())
    assert after["regime"] == before["regime"] == "cyclic" and after["events"] == before["events"]
    for k in ("G", "M", "h_over_delta", "predicted_regime", "conditions", "wall_s", "status", "logs"):
        assert after[k] == before[k]


def test_progress_lines_while_a_point_runs(tmp_path):
    out = tmp_path / "sw"
    p = sweep(out, "--progress-every", "0.3", M=("0.5",), env={"FAKE_LMP_ROW_SECONDS": "0.002"})
    assert p.returncode == 0, p.stderr
    lines = [l for l in p.stdout.splitlines() if l.strip().startswith("G1_M0.5_r0.1: step ")]
    assert lines, p.stdout
    assert all(w in lines[-1] for w in ("/2000 (", "t/t_gamma", "tau/sigma", "melt", "ETA")), lines[-1]


def test_resume_deck_of_the_shear_cell():
    cell = restart_deck(DECK.read_text())
    assert cell.startswith(DECK.read_text().split("\n" + DECK_RUN_MARK, 1)[0])     # the deck up to its own run
    assert "label           resume_from_restart" not in cell and "run             ${nsteps}" not in cell
    lines = [l.split() for l in cell.splitlines() if l.strip() and not l.startswith("#")]
    words = [l[0] for l in lines]
    assert "run" in words and lines[words.index("run")] == ["run", "${sweep_end}", "upto"]
    assert "write_restart" in words and words.index("write_restart") > words.index("run")
    assert lines[-1][0] == "if" and "jump SELF sweep_chunk" in cell
    resume = [l.split() for l in resume_deck(cell).splitlines() if l.strip() and not l.startswith("#")]
    rwords = [l[0] for l in resume]
    assert "read_data" not in rwords and not {"units", "atom_style", "boundary"} & set(rwords)
    k = rwords.index("read_restart")
    assert resume[rwords.index("newton")] == ["newton", "off"] and rwords.index("newton") > k
    assert rwords.index("communicate") > k and rwords.index("include") < k
    assert resume[rwords.index("reset_timestep")] == ["reset_timestep", "${restart_step}"]
    # after read_restart: the same body and the same chunked run as in.cell
    tail = lines[words.index("read_data") + 1:]
    rtail = [l for l in resume[k + 1:] if l[0] not in ("newton", "communicate", "reset_timestep")]
    assert rtail == tail


def test_replicas_change_the_time_step_only_and_extend_a_sweep(tmp_path):
    """--replicas 3 after a sweep without: the point itself is kept (not run again), replicas 1
    and 2 run with dt x (1 + 1e-6) and dt x (1 - 1e-6) (the parameter helper's dt, computed
    here), every other deck variable the same; collect classifies the point by majority."""
    out = tmp_path / "sw"
    assert sweep(out, M=("0.5",)).returncode == 0
    assert len(calls(tmp_path)) == 2                      # packing + the point
    p = sweep(out, "--replicas", "3", M=("0.5",))
    assert p.returncode == 0, p.stderr
    ran = [line.split()[0] for line in calls(tmp_path)[2:]]
    assert sorted(ran) == ["G1_M0.5_r0.1_rep1", "G1_M0.5_r0.1_rep2"]
    dt = shear_cell_params(1.0, 0.5, 0.1, h=6.6)["dt"]
    base = json.loads((out / "G1_M0.5_r0.1" / "params.json").read_text())["deck_variables"]
    assert base["dt"] == dt
    for name, want in (("G1_M0.5_r0.1_rep1", dt * (1 + 1e-6)), ("G1_M0.5_r0.1_rep2", dt * (1 - 1e-6))):
        v = json.loads((out / name / "params.json").read_text())["deck_variables"]
        assert v["dt"] == want and v["dt"] != dt
        assert {k: x for k, x in v.items() if k != "dt"} == {k: x for k, x in base.items() if k != "dt"}
        assert re.search(rf"variable dt +index {re.escape(repr(want))}\n", (out / name / "params.in").read_text())
    env = dict(os.environ, PYTHONPATH=str(POST))
    q = subprocess.run([sys.executable, "-m", "meltable_post.sweep", "collect", str(out)], capture_output=True,
                       text=True, env=env, timeout=120)
    assert q.returncode == 0, q.stderr
    assert "1 points by majority of their replicas, 1 as predicted, 0 split" in q.stdout
    lines = (out / "points_by_majority.csv").read_text().splitlines()
    assert lines[0].startswith("G,M,h_over_delta,replicas,regimes,majority,majority_count")
    assert lines[1].startswith("1.0,0.5,0.1,3,cyclic cyclic cyclic,cyclic,3,cyclic,True")
    assert len((out / "points.csv").read_text().splitlines()) == 4


def test_majority_of_replicas():
    def rows(*regimes, G=1.0):
        return [{"G": G, "M": 0.5, "h_over_delta": 0.1, "replica": k, "regime": r, "predicted_regime": "cyclic",
                 "line_distance": 2.0} for k, r in enumerate(regimes)]
    got = by_majority(rows("cyclic", "fully_melting", "cyclic") + rows("fully_melting", "cyclic", G=2.0)
                      + rows("cyclic", "fully_melting", "non_melting", G=3.0) + rows("non_melting", G=4.0))
    assert [(r["G"], r["majority"], r["majority_count"], r["agrees"]) for r in got] == [
        (1.0, "cyclic", 2, True), (2.0, "split", None, False), (3.0, "split", None, False),
        (4.0, "non_melting", 1, False)]
    assert got[0]["regimes"] == "cyclic fully_melting cyclic" and got[0]["replicas"] == 3


def test_default_length_follows_delta_over_h():
    """Five sticks of (Delta/h) t_gamma (the first and STICKS = 4 more), rounded up to
    10,000 steps, never below the size's minimum: at h/Delta = 0.03, t_gamma 65.8 and
    dt 1.26e-3, 5 x 33.3 x 52,200 = 8.70M steps."""
    from meltable_post.drivers.sweep_plan import STICKS, default_nsteps
    assert STICKS == 4
    steps = 5 / 0.03 * 65.8 / 1.26e-3
    assert default_nsteps(1_500_000, 0.03, 65.8, 1.26e-3) == int(np.ceil(steps / 1e4)) * 10000
    assert default_nsteps(1_500_000, 0.3, 65.8, 1.26e-3) == 1_500_000      # 0.87M: the minimum
    assert default_nsteps(0, 0.1, 65.8, 1.26e-3) % 10000 == 0


def run_points(out, points_text, *args):
    pf = Path(out).parent / "points.csv"
    pf.write_text(points_text)
    cmd = [sys.executable, "-m", "meltable_post.sweep", "run", "--points", str(pf), "--out", str(out),
           "--lmp", str(FAKE), "--mpirun", "none", "--thermo-every", "1", "--restart-every", "5000",
           "--cell", "walls", *args]
    e = dict(os.environ, PYTHONPATH=str(POST), FAKE_LMP_CALLS=str(Path(out).parent / "calls"))
    return subprocess.run(cmd, capture_output=True, text=True, env=e, timeout=120)


def test_points_file_gives_each_point_and_its_length_in_t_gamma(tmp_path):
    """--points: the rows (not a grid) are the points, at their own h/Delta; a row's
    length_t_gamma becomes its steps at its own time step, rounded up to 10,000."""
    out = tmp_path / "sw"
    p = run_points(out, "# a comment\nG,M,h_over_delta,length_t_gamma\n1,0.5,0.1,0.002\n2,0.05,0.03,0.25\n")
    assert p.returncode == 0, p.stderr
    assert sorted(d.name for d in out.glob("G*")) == ["G1_M0.5_r0.1", "G2_M0.05_r0.03"]
    for name, (G, M, hd, length) in (("G1_M0.5_r0.1", (1.0, 0.5, 0.1, 0.002)),
                                     ("G2_M0.05_r0.03", (2.0, 0.05, 0.03, 0.25))):
        q = shear_cell_params(G, M, hd, h=6.6)
        want = 10000 * int(np.ceil(length * q["t_gamma"] / q["dt"] / 10000))
        s = json.loads((out / name / "summary.json").read_text())
        assert s["nsteps"] == want and s["h_over_delta"] == hd and s["status"] == "ok"
    assert json.loads((out / "G1_M0.5_r0.1" / "summary.json").read_text())["nsteps"] == 10000
    assert json.loads((out / "G2_M0.05_r0.03" / "summary.json").read_text())["nsteps"] == 20000


@pytest.mark.parametrize("text, extra, words", [
    ("G,M\n1,0.5\n", [], "missing h_over_delta"),
    ("G,M,h_over_delta\n1,x,0.1\n", [], "row 2 is not a number"),
    ("G,M,h_over_delta,length_t_gamma\n1,0.5,0.1,-3\n", [], "row 2: every value must be > 0"),
    ("G,M,h_over_delta\n1,0.5,0.1\n", ["--G", "1"], "leave out --G, --M and --nsteps"),
])
def test_points_file_bad_input_is_refused_before_anything_runs(tmp_path, text, extra, words):
    out = tmp_path / "sw"
    p = run_points(out, text, *extra)
    assert p.returncode != 0 and words in p.stderr and "--points" in p.stderr
    assert not out.exists() and not calls(tmp_path)


def test_packing_seed_runs_the_point_on_another_packing_as_a_replica(tmp_path):
    """--packing-seed 7 prepares packing_quick_seed7 (another loose packing than the size's
    seed 3) and runs the point in G1_M0.5_r0.1_seed7; collect counts the two runs of the
    point as replicas (points_by_majority.csv)."""
    out = tmp_path / "sw"
    assert sweep(out, M=("0.5",)).returncode == 0
    p = sweep(out, "--packing-seed", "7", M=("0.5",))
    assert p.returncode == 0, p.stderr
    assert (out / "G1_M0.5_r0.1_seed7" / "summary.json").exists()
    a, b = (out / "packing_quick" / "shear.data").read_text(), (out / "packing_quick_seed7" / "shear.data").read_text()
    assert a != b and len(a.splitlines()) == len(b.splitlines())
    settings = json.loads((out / "G1_M0.5_r0.1_seed7" / "params.json").read_text())["settings"]
    assert settings["packing_seed"] == 7
    q = subprocess.run([sys.executable, "-m", "meltable_post.sweep", "collect", str(out)], capture_output=True,
                       text=True, env=dict(os.environ, PYTHONPATH=str(POST)), timeout=120)
    assert q.returncode == 0, q.stderr
    assert "1 points by majority of their replicas" in q.stdout
    rows = (out / "points.csv").read_text().splitlines()
    seeds = [r.split(",")[rows[0].split(",").index("packing_seed")] for r in rows[1:]]
    assert seeds == ["", "7"]
    r = sweep(out, "--packing-seed", "7", "--prepared", str(out / "packing_quick" / "prepared.data"), M=("0.5",))
    assert r.returncode != 0 and "--prepared and --packing-seed" in r.stderr


def test_estimate_predicts_core_hours_and_runs_nothing(tmp_path):
    """--estimate: per point, steps x grains x the loading cost per grain-step x the predicted
    regime's factor (604 grains of the walled quick cell, 203 ns; cyclic 1.3, fully melting 1.8),
    and the sum; no folder is made and nothing runs."""
    out = tmp_path / "sw"
    n = 20_000_000                                  # (the last --nsteps given wins)
    p = sweep(out, "--estimate", "--nsteps", str(n), M=("0.5", "0.05"))
    assert p.returncode == 0, p.stderr
    assert not out.exists() and not calls(tmp_path)
    lines = p.stdout.splitlines()
    want = {"G1_M0.5_r0.1": n * 604 * 203e-9 * 1.3, "G1_M0.05_r0.1": n * 604 * 203e-9 * 1.8}
    for name, core in want.items():
        row = [ln for ln in lines if ln.startswith(name)][0].split()
        assert int(row[1]) == n and float(row[3]) == pytest.approx(core / 3600, abs=0.005) and core > 3000
    assert lines[-1].startswith(f"2 points: {sum(want.values()) / 3600:.2f} core-hours predicted")
