"""Run lmp_meltable decks under MPI from pytest and read their output."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from meltable_post.logfile import read_thermo

REPO = Path(__file__).resolve().parents[2]


def lmp_executable() -> str:
    exe = os.environ.get("MELTABLE_LMP") or str(REPO / "build" / "lmp_meltable")
    if not Path(exe).is_file():
        raise FileNotFoundError(f"lmp_meltable not found at {exe}; build first (scripts/setup.sh)")
    return exe


def mpi_env() -> dict:
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def workdir(name: str) -> Path:
    base = Path(os.environ.get("MELTABLE_WORKDIR") or (REPO / "build" / "tests" / "deck-runs"))
    d = base / name
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d


class LammpsError(RuntimeError):
    pass


def run_deck(deck: Path | str, nranks: int, wdir: Path, variables: dict | None = None,
             log: str = "log.liggghts", timeout: float = 1200, check: bool = True):
    """Run `deck` on `nranks` MPI ranks in `wdir`; return (thermo blocks, log text).

    With check=False an error exit is returned, not raised (for bad-input tests).
    """
    mpiexec = os.environ.get("MELTABLE_MPIEXEC") or shutil.which("mpirun") or "mpirun"
    screen = log + ".screen"
    cmd = [mpiexec, "-np", str(nranks), lmp_executable(), "-in", str(deck), "-log", log,
           "-echo", "none", "-screen", screen]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.run(cmd, cwd=wdir, env=mpi_env(), capture_output=True, text=True,
                          timeout=timeout)
    logpath = Path(wdir) / log
    text = logpath.read_text(errors="replace") if logpath.exists() else ""
    screen_path = Path(wdir) / screen
    screen_text = screen_path.read_text(errors="replace") if screen_path.exists() else ""
    if check and (proc.returncode != 0 or "ERROR" in text):
        errs = [l for l in (text + screen_text).splitlines() if "ERROR" in l]
        raise LammpsError(f"{' '.join(cmd)} failed (rc={proc.returncode}):\n"
                          + "\n".join(errs[-5:]) + "\n" + proc.stdout[-2000:] + proc.stderr[-2000:])
    proc.screen = screen_text
    return (read_thermo(str(logpath)) if logpath.exists() else []), text + screen_text, proc


def expect_error(name: str, deck_text: str, expected: list, variables: dict | None = None,
                 nranks: int = 1, setup=None):
    """Run a deck that must fail: a non-zero exit and a LIGGGHTS ERROR line
    containing every word of `expected` (the first ERROR line).  `setup(wd)`
    may write input files first."""
    wd = workdir(name)
    if setup:
        setup(wd)
    deck = wd / "in.deck"
    deck.write_text(deck_text)
    _, text, proc = run_deck(deck, nranks, wd, variables, timeout=120, check=False)
    assert proc.returncode != 0, f"{name}: deck ran to the end"
    errors = [l for l in text.splitlines() if "ERROR" in l]
    assert errors, f"{name}: no ERROR line (crash?):\n{text[-2000:]}\n{proc.stderr[-2000:]}"
    for word in expected:
        assert word in errors[0], f"{name}: '{word}' not in {errors[0]!r}"
