"""Read the thermo output of a LIGGGHTS log file.

A LIGGGHTS log holds one thermo block per `run`: a header line of column
names (starting with `Step`), numeric rows, and a `Loop time of ...` line.
"""
from __future__ import annotations

import numpy as np


class ThermoBlock(dict):
    """Columns of one run's thermo output: name -> 1-d numpy array."""

    @property
    def nrows(self) -> int:
        return len(next(iter(self.values()))) if self else 0


def read_thermo(path: str) -> list[ThermoBlock]:
    """Return the thermo blocks of a log file, one per run, in order."""
    blocks: list[ThermoBlock] = []
    names: list[str] | None = None
    rows: list[list[float]] = []

    def close():
        if names is not None:
            data = np.array(rows, dtype=float).reshape(-1, len(names))
            blocks.append(ThermoBlock({n: data[:, k] for k, n in enumerate(names)}))

    with open(path, errors="replace") as fh:
        for line in fh:
            words = line.split()
            if not words:
                continue
            if words[0] == "Step":
                close()
                names, rows = words, []
                continue
            if names is None:
                continue
            if words[0] == "Loop" or line.startswith("ERROR") or line.startswith("WARNING"):
                if words[0] == "Loop":
                    close()
                    names, rows = None, []
                continue
            if len(words) != len(names):
                continue
            try:
                rows.append([float(w) for w in words])
            except ValueError:
                continue
    close()
    return blocks
