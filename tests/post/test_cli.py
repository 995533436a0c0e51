"""The `meltable` command (meltable_post.cli): every sub-command has --help,
bad values stop with one line (no traceback, no usage block), `python -m
meltable_post.drivers.packing --help` writes no file, pyproject.toml installs the
command, and `meltable run` drives a deck (tests/post/fake_lmp.py stands in
for lmp_meltable) with a progress line whose numbers are the log's last
row, read here by header name."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

import synthetic
from meltable_post.cli import SUBCOMMANDS
from meltable_post.drivers.sweep_plan import DECK
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING  # noqa: E402

HERE = Path(__file__).resolve().parent
POST = HERE.parents[1] / "post"
FAKE = HERE / "fake_lmp.py"


def meltable(*args, cwd=None, env=None):
    e = dict(os.environ, PYTHONPATH=str(POST), **(env or {}))
    return subprocess.run([sys.executable, "-m", "meltable_post.cli", *map(str, args)], capture_output=True,
                          text=True, env=e, cwd=cwd, timeout=120)


def one_error_line(proc, prog):
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"{prog}: error:") or lines[0].startswith("error:"), lines[0]
    return lines[0]


def test_pyproject_installs_the_command():
    tomllib = pytest.importorskip("tomllib")                 # Python >= 3.11
    meta = tomllib.loads((POST / "pyproject.toml").read_text())
    assert meta["project"]["scripts"]["meltable"] == "meltable_post.cli:main"
    deps = {d.split(">")[0].split("=")[0].strip() for d in meta["project"]["dependencies"]}
    assert {"numpy", "h5py", "matplotlib", "scipy"} <= deps
    for sub in ("packing", "params", "run", "events", "regime", "sweep", "field", "h5", "plot"):
        assert sub in SUBCOMMANDS


@pytest.mark.parametrize("sub", sorted(SUBCOMMANDS))
def test_help_of_each_subcommand(sub, tmp_path):
    proc = meltable(sub, "--help", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"usage: meltable {sub}")
    assert list(tmp_path.iterdir()) == []                     # --help writes nothing


def test_top_level_help_and_unknown_subcommand():
    proc = meltable("--help")
    assert proc.returncode == 0
    for sub in SUBCOMMANDS:
        assert f"  {sub} " in proc.stdout
    line = one_error_line(meltable("nope"), "meltable")
    assert "unknown sub-command 'nope'" in line and "packing" in line


def test_packing_help_writes_no_file(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "meltable_post.drivers.packing", "--help"], cwd=tmp_path,
                          capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(POST)), timeout=60)
    assert proc.returncode == 0 and "DATA_FILE" in proc.stdout
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, text", [
    (["params", "--G", "x", "--M", "1", "--h-over-delta", "1"], "argument --G: invalid float value: 'x'"),
    (["params", "--G", "-1", "--M", "1", "--h-over-delta", "1"], "must be > 0"),
    (["params", "--G", "1", "--M", "1", "--h-over-delta", "1", "--nsteps", "0"], "--nsteps must be >= 1"),
    (["params", "--M", "1", "--h-over-delta", "1"], "the following arguments are required: --G"),
    (["packing", "out.data", "--layers", "0"], "--layers must be >= 1"),
    (["packing", "out.data", "--d-max", "2"], "need d_min <= d_max <= spacing"),
    (["run", "no_such_deck"], "deck no_such_deck not found"),
    (["run", str(DECK), "--np", "0"], "--np must be >= 1"),
    (["events", "no_log"], "not found"),
    (["plot", "no_log"], "no such file: no_log"),
    (["regime", "no_log", "--out", "o"], "not found"),
    (["field", "--H", "7parsec", "--theta0", "1", "--theta-m", "2", "--rho", "1", "--cp", "1", "--ks", "1",
      "--h", "1cm", "--vd", "1m/s", "--kd", "1Pa/m"], "unit 'parsec'"),
    (["conditions", "--G", "1", "--M", "0", "--h-over-delta", "1"], "M"),
    (["sweep", "run", "--G", "1", "--M", "1", "--out", "s", "--np", "0"], "--np must be >= 1"),
])
def test_bad_values_give_one_line(args, text, tmp_path):
    line = one_error_line(meltable(*args, cwd=tmp_path), f"meltable {args[0]}")
    assert text in line, line


def run_fake(tmp_path, **env):
    kd, vd = 0.05, 0.1
    (tmp_path / "params.in").write_text(synthetic.params_text(kd, vd) + "variable nsteps equal 400\n"
                                        "variable thermo_every equal 10\n")
    return meltable("run", DECK, "--dir", tmp_path, "--log", "log.cell", "--lmp", FAKE, "--every", "0.2",
                    "--var", "params", "params.in", "--var", "data", "prepared.data", cwd=tmp_path,
                    env=dict({"MELTABLE_MPIRUN": "none"}, **env))


def test_run_prints_progress_from_the_log(tmp_path):
    from meltable_post.readers.logfile import read_thermo
    proc = run_fake(tmp_path)
    assert proc.returncode == 0, proc.stderr
    last = proc.stdout.strip().splitlines()[-1]
    block = read_thermo(str(tmp_path / "log.cell"))[-1]
    assert "step 400/400 (100 %)" in last, last
    assert f"tau/sigma {block['wall[6]'][-1]:.3f}" in last
    assert f"melt {block['heat[3]'][-1]:.4f}" in last
    gap0 = block[WALL_SHEAR_SPRING.of("wall")("gap")][0]
    assert f"t/t_gamma {block['Time'][-1] * 0.1 / gap0:.3g}" in last


def test_run_error_is_one_line(tmp_path):
    proc = run_fake(tmp_path, FAKE_LMP_ERROR_POINT=tmp_path.name, FAKE_LMP_ERROR_AT_STEP="50")
    line = one_error_line(proc, "meltable run")
    assert "ERROR: Lost atoms" in line
