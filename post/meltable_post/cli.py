"""The `meltable` command: one entry point to the tools of meltable_post.

    meltable SUBCOMMAND [options]        (meltable SUBCOMMAND --help for each)

Each sub-command is the command line of one module, which also runs as
`python -m meltable_post.<module>`:

    packing    -> drivers.packing      params -> drivers.params      run   -> drivers.run
    events     -> analysis.events      regime -> analysis.regime     sweep -> sweep
    field      -> analysis.field       h5     -> drivers.h5          plot  -> plots.plot_cell
    conditions -> analysis.conditions  stages -> plots.stages

Bad input stops with one line on stderr, `meltable SUB: error: ...`.
"""
from __future__ import annotations

import importlib
import sys

from .base import cliutil
from .base.version import version

# sub-command -> (module, one-line description)
SUBCOMMANDS = {
    "packing": ("drivers.packing", "write a shear-cell packing (LIGGGHTS data file)"),
    "params": ("drivers.params", "shear-cell deck variables from G, M, h/Delta (with C1-C3)"),
    "run": ("drivers.run", "run a deck under MPI with progress lines (step, t/t_gamma, tau/sigma, melt, ETA)"),
    "events": ("analysis.events", "slip events of a shear-cell run"),
    "regime": ("analysis.regime", "slip events and regime class of a run (events.csv, summary.json)"),
    "sweep": ("sweep", "resumable (G, M) sweeps: run, point, status, collect (the phase diagram)"),
    "field": ("analysis.field", "a real fault (Table 1 quantities) to G, M, h/Delta and a recurrence in years"),
    "conditions": ("analysis.conditions", "C1-C3 and the predicted regime of a point (G, M, h/Delta)"),
    "h5": ("drivers.h5", "one HDF5 file (+ XDMF for ParaView) of a run folder"),
    "plot": ("plots.plot_cell", "plot a shear-cell run: tau/sigma, theta, melt fraction against t/t_gamma"),
    "stages": ("plots.stages", "the four stages of one cyclic slip (the paper's Fig. 4), rendered offscreen"),
}


def usage() -> str:
    width = max(map(len, SUBCOMMANDS))
    lines = ["usage: meltable SUBCOMMAND [options]   (meltable SUBCOMMAND --help for its options)", "",
             "Meltable-DEM post-processing and run tools (docs/tutorial.md).", "", "sub-commands:"]
    lines += [f"  {name:{width}s}  {desc}" for name, (_, desc) in SUBCOMMANDS.items()]
    lines += ["", "meltable --version prints the package version."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        sys.stdout.write(usage())
        return
    if argv[0] == "--version":
        print(f"meltable {version()}")
        return
    sub, rest = argv[0], argv[1:]
    if sub not in SUBCOMMANDS:
        sys.exit(f"meltable: error: unknown sub-command '{sub}' (allowed: {', '.join(SUBCOMMANDS)}; "
                 "meltable --help)")
    prog = f"meltable {sub}"
    module = importlib.import_module(f".{SUBCOMMANDS[sub][0]}", __package__)
    cliutil._prog_override[:] = [prog]
    try:
        cliutil.guarded(module.main, rest, prog=prog)
    finally:
        cliutil._prog_override.clear()


if __name__ == "__main__":
    main()
