"""Read the file of a `fix ave/time ... file` (mode scalar, the default) by
the names of its header.

The file starts with two comment lines, `# Time-averaged data for fix ID`
and `# TimeStep <names>`, the names being the fix's inputs as the deck
wrote them (`v_sig`, `c_ke_gouge`, `f_wall[6]`); then one row per output
step.

    from meltable_post.readers.avetime import read_ave_time
    d = read_ave_time("levels.dat")
    d["TimeStep"], d["v_sig"]
"""
from __future__ import annotations

import numpy as np


def read_ave_time(path) -> dict[str, np.ndarray]:
    """{name: 1-d array} of a fix ave/time file (mode scalar), `TimeStep` included."""
    names = None
    rows = []
    with open(path) as fh:
        for number, line in enumerate(fh, start=1):
            words = line.split()
            if not words:
                continue
            if words[0].startswith("#"):
                words = line.lstrip()[1:].split()
                if words[:1] == ["TimeStep"]:
                    if "Number-of-rows" in words:
                        raise ValueError(f"{path}: a fix ave/time of mode vector (only mode scalar is read)")
                    names = words
                continue
            if names is None:
                raise ValueError(f"{path}: line {number} before the '# TimeStep ...' header")
            if len(words) != len(names):
                raise ValueError(f"{path}: line {number} has {len(words)} values, the header {len(names)} names")
            rows.append([float(w) for w in words])
    if names is None:
        raise ValueError(f"{path}: no '# TimeStep ...' header line")
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}
