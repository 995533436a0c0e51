"""Read LIGGGHTS text dumps (`dump custom`, `write_dump ... custom`, `dump
local`), plain or gzipped, by column name.

A snapshot is `ITEM: TIMESTEP`, an optional `ITEM: LABEL`, `ITEM: NUMBER OF
ATOMS` (`ENTRIES` for dump local), `ITEM: BOX BOUNDS` with three lines,
then `ITEM: ATOMS <names>` (`ITEM: ENTRIES <names>`) and one row per atom
(entry).  The names are what the deck asked for: `id`, `x`, `f_Temp`,
`c_contacts[4]`, ...

    from meltable_post.readers.dump import read_dump
    snaps = read_dump("state")                 # every snapshot, in order
    last = snaps[-1]
    last.step, len(last), last["f_Temp"]       # a column by name
    last.cols("x", "y", "z")                   # (n, 3) array
    last.data                                  # the whole (n, ncolumns) array
"""
from __future__ import annotations

import gzip
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class Snapshot:
    """One snapshot of a dump: its step, box, column names and rows."""
    step: int
    box: np.ndarray                  # (3, 2) lo hi per axis; (3, 3) lo hi tilt if triclinic
    columns: tuple[str, ...]
    data: np.ndarray                 # (rows, len(columns)), float
    kind: str = "ATOMS"              # ATOMS (dump custom) or ENTRIES (dump local)
    periodic: tuple[bool, ...] = ()  # per axis, from the BOX BOUNDS flags (pp: periodic); () if none

    def __len__(self) -> int:
        return len(self.data)

    def index(self, name: str) -> int:
        """0-based column of `name`."""
        try:
            return self.columns.index(name)
        except ValueError:
            raise KeyError(f"dump has no column '{name}' (columns: {' '.join(self.columns)})") from None

    def __getitem__(self, name: str) -> np.ndarray:
        """Column `name` as a 1-d array."""
        return self.data[:, self.index(name)]

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def cols(self, *names: str) -> np.ndarray:
        """Columns `names` side by side, (rows, len(names))."""
        return self.data[:, [self.index(n) for n in names]]

    def sorted_by(self, name: str = "id") -> "Snapshot":
        """The same snapshot with its rows in increasing order of column `name`."""
        order = np.argsort(self[name], kind="stable")
        return Snapshot(self.step, self.box, self.columns, self.data[order], self.kind, self.periodic)


def _open_text(path):
    path = Path(path)
    with open(path, "rb") as fh:
        gz = fh.read(2) == b"\x1f\x8b"
    return gzip.open(path, "rt") if gz else open(path)


def parse_dump(text: str) -> list[Snapshot]:
    """The snapshots of a dump's text."""
    lines = text.splitlines()
    snaps: list[Snapshot] = []
    k, n_lines = 0, len(lines)
    while k < n_lines:
        if not lines[k].strip():
            k += 1
            continue
        if lines[k].strip() != "ITEM: TIMESTEP":
            raise ValueError(f"dump line {k + 1}: expected 'ITEM: TIMESTEP', got {lines[k]!r}")
        step, count, box, periodic, k = int(lines[k + 1]), None, None, (), k + 2
        while True:
            item = lines[k].strip()
            if not item.startswith("ITEM:"):
                raise ValueError(f"dump line {k + 1}: expected an ITEM line, got {lines[k]!r}")
            words = item.split()[1:]
            if words == ["LABEL"]:
                k += 2
            elif words[:2] == ["NUMBER", "OF"]:
                count, k = int(lines[k + 1]), k + 2
            elif words[:2] == ["BOX", "BOUNDS"]:
                box = np.array([[float(w) for w in l.split()] for l in lines[k + 1:k + 4]])
                flags = [w for w in words[2:] if w not in ("xy", "xz", "yz")]
                periodic = tuple(f == "pp" for f in flags) if len(flags) == 3 else ()
                k += 4
            else:                    # ITEM: ATOMS <names> / ITEM: ENTRIES <names>
                if count is None:
                    raise ValueError(f"dump line {k + 1}: no 'ITEM: NUMBER OF' before {item!r}")
                kind, columns = words[0], tuple(words[1:])
                rows = lines[k + 1:k + 1 + count]
                if len(rows) < count:
                    raise ValueError(f"dump snapshot at step {step}: {len(rows)} of {count} rows")
                data = np.array(" ".join(rows).split(), dtype=float)
                if data.size != count * len(columns):
                    raise ValueError(f"dump snapshot at step {step}: {data.size} values for {count} rows "
                                     f"of {len(columns)} columns")
                snaps.append(Snapshot(step, box, columns, data.reshape(count, len(columns)), kind, periodic))
                k += 1 + count
                break
    return snaps


def read_dump(path) -> list[Snapshot]:
    """The snapshots of a text dump file (gzipped or not), in order."""
    with _open_text(path) as fh:
        return parse_dump(fh.read())


def read_steps(path) -> dict[int, Snapshot]:
    """The snapshots of a dump file by step (a later snapshot of a step wins)."""
    return {s.step: s for s in read_dump(path)}


def read_last(path) -> Snapshot:
    """The last snapshot of a dump file (a `write_dump` file has one)."""
    snaps = read_dump(path)
    if not snaps:
        raise ValueError(f"{path}: no snapshot")
    return snaps[-1]
