"""meltable_post: post-processing for the meltable LIGGGHTS package.

The package is layered; a module imports only from its own layer or from
the layers below it, and the modules of one layer import each other
without a cycle (tests/post/test_layers.py checks both):

  base      what every layer shares: cliutil (the command lines' parser and
            errors), atomic (result files written whole), launch (the
            repository root REPO, the executable, the MPI launcher and the
            environment of a run), version
  readers   the files LIGGGHTS and the tools write, by name: logfile (thermo
            blocks), avetime (fix ave/time), outputs (the fixes' global
            outputs), dump (dump custom / local), contacts (compute
            pair/gran/local by meaning), paramfile (a params.in), series (the
            shear cell's thermo and the names of its fixes)
  analysis  what a run means: events (slip events), regime (a run's regime),
            conditions (C1-C3 and the predicted regime), field (a real fault),
            cost (a sweep point's core-hours)
  drivers   what makes and runs decks and exports results: packing, params
            (deck variables from G, M, h/Delta), run (lmp_meltable under MPI,
            progress lines), sweep_plan, sweep_points and sweep_tables (a
            (G, M) sweep's plan, the running and resuming of its points, its
            tables), campaign (publishing a sweep's points), h5 (HDF5 + XDMF
            of a run)
  plots     figures: plot_cell, plot_thermo, stages (the four stages of a
            slip), phase_diagram (a sweep's figures, the paper's Fig. 3)

On top, beside this file, the command lines that use several layers: cli
(the `meltable` command, pip install -e ./post) and sweep (`meltable
sweep`, which plans, runs, tabulates and draws).
"""
# the layers, bottom first: the subpackages of the same names
LAYERS = ("base", "readers", "analysis", "drivers", "plots")

__all__ = ["analysis", "base", "drivers", "plots", "readers"]
