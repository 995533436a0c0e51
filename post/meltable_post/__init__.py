"""meltable_post: post-processing for the meltable LIGGGHTS package.

Modules:
  logfile    - read thermo blocks of a LIGGGHTS log into numpy arrays
  outputs    - the names of the fixes' global outputs (thermo columns by name)
  dump       - read dump custom / dump local files by column name
  packing    - write rank-independent LIGGGHTS data files (shear cells, pairs), read them back
  params     - shear-cell deck variables from G, M, h/Delta; read a parameter file
  run        - run lmp_meltable decks under MPI
  events     - stick-slip events of a shear-cell series
  plot_cell, plot_thermo - plots
"""
__all__ = ["dump", "events", "logfile", "outputs", "packing", "params", "run"]
