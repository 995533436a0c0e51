"""Readers of the files LIGGGHTS and the tools write (logs, dumps, fix
outputs, fix ave/time files, contact dumps, parameter files), by name."""
