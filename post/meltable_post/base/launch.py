"""The repository this package lives in (REPO) and how the package starts
LIGGGHTS: the executable, the MPI launcher and the environment of an MPI run.

Environment:
  MELTABLE_LMP      the executable (default <repository>/build/lmp_meltable)
  MELTABLE_MPIRUN   the launcher prefix, `{np}` replaced by the rank count,
                    e.g. "mpirun -np {np}", "srun", "srun -n {np}"; "none"
                    runs the executable directly (one process).  Without
                    `{np}` the prefix is used as given (it fixes the ranks):
                    `meltable run` and the examples take it so, while
                    run_deck (the tests, which need their rank counts) uses
                    it only when it holds `{np}`.
  MELTABLE_MPIEXEC  else the MPI launcher given `-np N` (default mpirun on PATH)

Open MPI is allowed to run as root and to start more ranks than cores
(mpi_env) unless the environment says otherwise.
"""
from __future__ import annotations

import os
import shlex
import shutil
from pathlib import Path

POST = Path(__file__).resolve().parents[2]      # the folder holding meltable_post (its PYTHONPATH)
REPO = POST.parent                              # the repository: examples/, build/


def executable_path(lmp: str) -> str:
    """An executable as a run in another folder sees it: a path (it names a
    folder) made absolute, since every run starts in its own work folder; a
    bare name is left to PATH."""
    return str(Path(lmp).resolve()) if os.sep in lmp else lmp


def default_lmp() -> str:
    """The executable's default: MELTABLE_LMP, else the build folder's lmp_meltable."""
    return executable_path(os.environ.get("MELTABLE_LMP") or str(REPO / "build" / "lmp_meltable"))


def lmp_executable() -> str:
    """The lmp_meltable to run: MELTABLE_LMP, else the build folder's."""
    exe = default_lmp()
    if not Path(exe).is_file():
        raise FileNotFoundError(f"lmp_meltable not found at {exe}; build first (scripts/setup.sh)")
    return exe


def mpiexec() -> str:
    """The MPI launcher: MELTABLE_MPIEXEC, else mpirun."""
    return os.environ.get("MELTABLE_MPIEXEC") or shutil.which("mpirun") or "mpirun"


def launcher(nranks: int, template: str | None = None, fixed_ok: bool = True) -> list[str]:
    """The launcher prefix for `nranks` ranks from a template ({np} replaced;
    "none" = no launcher, one process; an empty one given: none either):
    `template`, else MELTABLE_MPIRUN, else MELTABLE_MPIEXEC -np N.  With
    fixed_ok=False a template without {np} is passed over (the rank count
    must be honoured).  ValueError for "none" with more than one rank."""
    given = template is not None
    template = (template if given else os.environ.get("MELTABLE_MPIRUN", "")).strip()
    if template == "none":
        if nranks != 1:
            raise ValueError(f"MELTABLE_MPIRUN=none runs one process; {nranks} ranks asked for")
        return []
    if (template or given) and ("{np}" in template or fixed_ok):
        return shlex.split(template.replace("{np}", str(nranks)))
    return [mpiexec(), "-np", str(nranks)]


def mpi_env() -> dict:
    """The environment for an MPI run: Open MPI allowed as root and to
    oversubscribe, and not binding ranks to cores.  Open MPI binds the ranks of
    a run of one or two ranks to cores counted from core 0, so two such runs
    started side by side (a sweep, ctest -j) share the same core at half speed
    each; with the policy `none` the kernel spreads them.  Each setting can be
    overridden from the environment (e.g. OMPI_MCA_hwloc_base_binding_policy=core
    for a benchmark that owns the machine)."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env.setdefault("OMPI_MCA_hwloc_base_binding_policy", "none")
    return env
