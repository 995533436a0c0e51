"""Read the thermo output of a LIGGGHTS log file.

A LIGGGHTS log holds one thermo block per `run`: a header line of column
names (starting with `Step`), numeric rows, and a `Loop time of ...` line.
A log cut off mid-run (a killed run) ends its last block at the last
complete row.

Column names are the header's words.  LIGGGHTS prints only the first 8
characters of a `c_`, `f_` or `v_` name (prefix dropped, index included:
`v_theta_hat` -> `theta_ha`, `f_wall[6]` -> `wall[6]`), so two thermo
quantities can print the same header word (`v_theta_hat` and
`v_theta_hatmax` both as `theta_ha`).  Both columns are kept: the first
under the word itself, the k-th repeat under `WORD#k` (`theta_ha`,
`theta_ha#2`, in the order of the header, which is the order of
`thermo_style`).  `ThermoBlock.header` keeps the header's words as
printed.
"""
from __future__ import annotations

import numpy as np


class ThermoBlock(dict):
    """Columns of one run's thermo output: name -> 1-d numpy array (names
    unique: see the module doc for repeated header words)."""

    header: tuple[str, ...] = ()

    @property
    def nrows(self) -> int:
        return len(next(iter(self.values()))) if self else 0


def column_keys(header) -> list[str]:
    """Unique keys of the header words: the k-th repeat of WORD is `WORD#k`."""
    seen: dict[str, int] = {}
    keys = []
    for word in header:
        seen[word] = seen.get(word, 0) + 1
        keys.append(word if seen[word] == 1 else f"{word}#{seen[word]}")
    return keys


def read_thermo(path: str) -> list[ThermoBlock]:
    """Return the thermo blocks of a log file, one per run, in order."""
    blocks: list[ThermoBlock] = []
    names: list[str] | None = None
    rows: list[list[float]] = []

    def close():
        if names is not None:
            data = np.array(rows, dtype=float).reshape(-1, len(names))
            block = ThermoBlock({n: data[:, k] for k, n in enumerate(column_keys(names))})
            block.header = tuple(names)
            blocks.append(block)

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


def join_blocks(blocks, names=None) -> dict:
    """Thermo blocks of one run (a run and its continuations from restart
    files, in order) joined into one series: a block starting at step s
    replaces the rows at steps >= s before it.  `names`: the columns to keep
    (default: those of the first block); a block lacking one is left out."""
    blocks = [b for b in blocks if "Step" in b and b.nrows]
    if not blocks:
        return {}
    names = list(names or blocks[0].keys())
    out = {n: np.empty(0) for n in names}
    for b in blocks:
        if not all(n in b for n in names):
            continue
        keep = out["Step"] < b["Step"][0]
        out = {n: np.concatenate([out[n][keep], b[n]]) for n in names}
    return out


def loop_core_seconds(path: str) -> float:
    """The core-seconds of a log's finished runs: the sum of `Loop time of T on
    N procs` over its runs, T x N (a run cut off by a kill prints none)."""
    total = 0.0
    with open(path, errors="replace") as fh:
        for line in fh:
            if line.startswith("Loop time of "):
                words = line.split()
                try:
                    total += float(words[3]) * int(words[5])
                except (IndexError, ValueError):
                    continue
    return total
