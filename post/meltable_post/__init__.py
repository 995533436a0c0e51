"""meltable_post: post-processing for the meltable LIGGGHTS package.

Modules:
  logfile    - read thermo blocks of a LIGGGHTS log into numpy arrays
  avetime    - read a fix ave/time file by the names of its header
  outputs    - the names of the fixes' global outputs (thermo columns by name)
  dump       - read dump custom / dump local files by column name
  contacts   - dump local of compute pair/gran/local by the meaning of its columns
  packing    - write rank-independent LIGGGHTS data files (shear cells, pairs), read them back
  params     - shear-cell deck variables from G, M, h/Delta; read a parameter file
  run        - run lmp_meltable decks under MPI (launcher MELTABLE_MPIRUN), progress lines
  events     - stick-slip events of a shear-cell series
  regime, conditions, field, sweep - regimes, C1-C3, real faults, (G, M) sweeps
  h5         - one HDF5 file (+ XDMF for ParaView) of a run folder
  plot_cell, plot_thermo - plots
  cli        - the `meltable` command (pip install -e ./post); cliutil: its parser and errors
"""
__all__ = ["avetime", "contacts", "dump", "events", "h5", "logfile", "outputs", "packing", "params", "run"]
