"""Run lmp_meltable decks under MPI from Python: the one run driver of the
tests, the benchmarks and the examples.

Environment:
  MELTABLE_LMP      the executable (default <repository>/build/lmp_meltable)
  MELTABLE_MPIEXEC  the MPI launcher, given `-np N` (default mpirun on PATH)

(The shell examples take a whole launcher prefix in MELTABLE_MPIRUN
instead, e.g. "srun", default "mpirun --oversubscribe -np N".)
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from .logfile import read_thermo
from .packing import shear_cell

REPO = Path(__file__).resolve().parents[2]
STOCK_SHEAR = REPO / "examples" / "stock_shear"


class LammpsError(RuntimeError):
    pass


def lmp_executable() -> str:
    """The lmp_meltable to run: MELTABLE_LMP, else the build folder's."""
    exe = os.environ.get("MELTABLE_LMP") or str(REPO / "build" / "lmp_meltable")
    if not Path(exe).is_file():
        raise FileNotFoundError(f"lmp_meltable not found at {exe}; build first (scripts/setup.sh)")
    return exe


def mpiexec() -> str:
    """The MPI launcher: MELTABLE_MPIEXEC, else mpirun."""
    return os.environ.get("MELTABLE_MPIEXEC") or shutil.which("mpirun") or "mpirun"


def mpi_env() -> dict:
    """The environment for an MPI run: Open MPI allowed as root and to oversubscribe."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def run_deck(deck: Path | str, nranks: int, wdir: Path, variables: dict | None = None,
             log: str = "log.liggghts", timeout: float = 1200, check: bool = True, lmp: str | None = None):
    """Run `deck` on `nranks` MPI ranks in `wdir` (`-var` for each of
    `variables`); return (thermo blocks, log + screen text, completed process).

    With check=False an error exit is returned, not raised (for bad-input tests).
    """
    screen = log + ".screen"
    cmd = [mpiexec(), "-np", str(nranks), lmp or lmp_executable(), "-in", str(deck), "-log", log,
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


def prepare_shear_cell(wdir: Path | str, seed: int, variables: dict | None = None, nranks: int = 1,
                       log: str = "log.prepare", lmp: str | None = None, **geometry):
    """Write a shear-cell packing (meltable_post.packing.shear_cell) to
    wdir/shear.data and compress it with examples/stock_shear/in.prepare into
    wdir/prepared.data.  Returns (geometry, common) where common holds the
    variables every stock-shear deck needs (deckdir, area, ntop) plus
    `variables`."""
    geo = shear_cell(str(Path(wdir) / "shear.data"), seed=seed, **geometry)
    common = dict({"deckdir": STOCK_SHEAR, "area": geo["area"], "ntop": geo["n_wall"]}, **(variables or {}))
    run_deck(STOCK_SHEAR / "in.prepare", nranks, wdir,
             dict(common, data="shear.data", prepared="prepared.data"), log=log, lmp=lmp)
    return geo, common
