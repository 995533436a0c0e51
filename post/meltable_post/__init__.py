"""meltable_post: post-processing for the meltable LIGGGHTS package.

Modules:
  logfile  - read thermo blocks of a LIGGGHTS log into numpy arrays
  packing  - write rank-independent LIGGGHTS data files (shear cells, pairs)
"""
__all__ = ["logfile", "packing"]
