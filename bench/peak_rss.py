#!/usr/bin/env python3
"""Run a command and write its peak resident memory to a file (bench/suite.py's memory column).

    peak_rss.py OUT CMD [ARG ...]

Runs CMD, then writes to OUT.RANK the largest resident set size (KiB) that CMD or any process
it waited for reached (getrusage RUSAGE_CHILDREN: the kernel's high-water mark, not a sample),
RANK being the MPI rank the launcher gives (Open MPI, MPICH / PMI, PMIx, Slurm), else 0.  Put it
between the launcher and the executable, `mpirun -np 2 peak_rss.py OUT lmp -in ...`, so that
each rank measures its own process.  Exits with CMD's exit status.
"""
from __future__ import annotations

import os
import resource
import subprocess
import sys

RANK_VARIABLES = ("OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID")


def launcher_rank(env=os.environ) -> str:
    """The MPI rank of this process from the launcher's environment ("0" without one)."""
    for name in RANK_VARIABLES:
        if env.get(name, "").isdigit():
            return env[name]
    return "0"


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        sys.stderr.write("usage: peak_rss.py OUT CMD [ARG ...]\n")
        return 2
    out, cmd = argv[0], argv[1:]
    rc = subprocess.call(cmd)
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss   # KiB on Linux
    with open(f"{out}.{launcher_rank()}", "w") as f:
        f.write(f"{peak_kib}\n")
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
