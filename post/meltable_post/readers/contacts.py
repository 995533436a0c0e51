"""Per-contact output of `compute pair/gran/local` (dump local, write_dump
local) by the meaning of its columns.

A dump local header names the compute's columns by position only
(`ITEM: ENTRIES c_contacts[1] c_contacts[2] c_contacts[10] ...`).  What
column n of the compute holds follows from its keywords alone, in the order
LIGGGHTS 3.8.0 writes them (compute_pair_gran_local.cpp), whatever the order
of the keywords in the deck:

    pos (6) vel (6) id (3) force (3) force_normal (3) force_tangential (3)
    torque (3) torque_normal (3) torque_tangential (3) history (one per slot)
    contactArea (1) delta (1) contactPoint (3) ms_id (2) heatFlux (1)

`history` is the pair style's contact history: for `pair_style gran model
meltable ... contact_output yes` the slots of src_meltable/meltable_history.h
(HISTORY below, checked against the header by
tests/post/test_contact_columns.py); without `contact_output yes` the 4
tangential slots HISTORY_TANGENTIAL (the bond slots then live in bond
records, docs/pair_gran_meltable.md "Contact history"); pass it as
`history=HISTORY_TANGENTIAL`.  A
vector's components are its name with x, y, z appended (`force_normalx`,
`shearx`, `bond_rollz`), as the history slots are named.

    from meltable_post.readers.contacts import deck_keywords, read_contacts
    keywords = deck_keywords("in.common")      # "id force_normal force_tangential history"
    snaps = read_contacts("contacts", keywords)
    c = snaps[-1]
    c["delta_b"], c.vector("force_normal"), c.cols("id_i", "id_j")
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .dump import Snapshot, read_dump

# enum meltable::history::Slot (src_meltable/meltable_history.h), in slot order
HISTORY = (
    "shearx", "sheary", "shearz",                 # tangential (Mindlin) spring
    "delta_b",                                    # bond overlap (> 0: bonded)
    "contact_radius",
    "delta_s",                                    # solid overlap
    "melt_involved",
    "dissipated_power",
    "tangential_stiffness",
    "bond_shearx", "bond_sheary", "bond_shearz",
    "bond_rollx", "bond_rolly", "bond_rollz",
    "bond_twist",
    "bond_failure_index",
    "bond_energy",
)
# meltable::history::kContactStored: the history without contact_output, in order
HISTORY_TANGENTIAL = ("shearx", "sheary", "shearz", "tangential_stiffness")


def _vector(name: str) -> tuple[str, ...]:
    return tuple(name + axis for axis in "xyz")


# the compute's keywords and their columns, in the order the compute writes them
KEYWORD_COLUMNS = (
    ("pos", _vector("pos_i") + _vector("pos_j")),
    ("vel", _vector("vel_i") + _vector("vel_j")),
    ("id", ("id_i", "id_j", "periodic")),
    ("force", _vector("force")),
    ("force_normal", _vector("force_normal")),
    ("force_tangential", _vector("force_tangential")),
    ("torque", _vector("torque")),
    ("torque_normal", _vector("torque_normal")),
    ("torque_tangential", _vector("torque_tangential")),
    ("history", None),                            # the pair style's history slots
    ("contactArea", ("contact_area",)),
    ("delta", ("delta",)),
    ("contactPoint", _vector("contact_point")),
    ("ms_id", ("ms_id_i", "ms_id_j")),
    ("heatFlux", ("heat_flux",)),
)


def columns(keywords, compute_id: str = "contacts", history=HISTORY) -> dict[str, str]:
    """{meaning: dump local column name `c_ID[n]`} of a compute pair/gran/local
    with these keywords (a string or a list, as in the deck)."""
    words = keywords.split() if isinstance(keywords, str) else list(keywords)
    known = [k for k, _ in KEYWORD_COLUMNS]
    unknown = [w for w in words if w not in known]
    if unknown:
        raise ValueError(f"compute pair/gran/local: unknown keyword(s) {' '.join(unknown)} "
                         f"(known: {' '.join(known)})")
    out: dict[str, str] = {}
    n = 0
    for keyword, names in KEYWORD_COLUMNS:
        if keyword not in words:
            continue
        for name in (history if names is None else names):
            n += 1
            out[name] = f"c_{compute_id}[{n}]"
    return out


def deck_keywords(deck, compute_id: str = "contacts") -> str:
    """The keywords of `compute <compute_id> <group> pair/gran/local ...` in a deck
    file (that file only, not the files it includes): the deck owns them."""
    text = Path(deck).read_text().replace("&\n", " ")
    found = set()
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if words[:2] == ["compute", compute_id] and len(words) > 3 and words[3] == "pair/gran/local":
            found.add(" ".join(words[4:]))
    if len(found) != 1:
        what = "no" if not found else f"{len(found)} different"
        raise ValueError(f"{deck}: {what} 'compute {compute_id} ... pair/gran/local' line(s)")
    return found.pop()


class Contacts:
    """One dump local snapshot of a compute pair/gran/local, its columns by meaning."""

    def __init__(self, snapshot: Snapshot, layout: dict[str, str]):
        self.snapshot = snapshot
        self.layout = layout

    @property
    def step(self) -> int:
        return self.snapshot.step

    def __len__(self) -> int:
        return len(self.snapshot)

    def column(self, meaning: str) -> str:
        """The dump column name of `meaning`."""
        try:
            return self.layout[meaning]
        except KeyError:
            raise KeyError(f"compute pair/gran/local has no column '{meaning}' "
                           f"(its columns: {' '.join(self.layout)})") from None

    def __contains__(self, meaning: str) -> bool:
        return meaning in self.layout and self.layout[meaning] in self.snapshot

    def __getitem__(self, meaning: str) -> np.ndarray:
        """Column `meaning` as a 1-d array (KeyError if the dump left it out)."""
        return self.snapshot[self.column(meaning)]

    def cols(self, *meanings: str) -> np.ndarray:
        """Columns `meanings` side by side, (rows, len(meanings))."""
        return self.snapshot.cols(*(self.column(m) for m in meanings))

    def vector(self, name: str) -> np.ndarray:
        """The (rows, 3) components of vector `name` (force_normal, shear, bond_roll, ...)."""
        return self.cols(*_vector(name))

    def rows(self, index) -> "Contacts":
        """The contacts of rows `index` (an index array or a boolean mask), in that order."""
        s = self.snapshot
        return Contacts(Snapshot(s.step, s.box, s.columns, s.data[index], s.kind, s.periodic), self.layout)

    def sorted_by_pair(self) -> "Contacts":
        """The same contacts ordered by (id_i, id_j)."""
        return self.rows(np.lexsort((self["id_j"], self["id_i"])))


def read_contacts(path, keywords, compute_id: str = "contacts", history=HISTORY) -> list[Contacts]:
    """The snapshots of a dump local file of compute `compute_id` (pair/gran/local
    with `keywords`), in order."""
    layout = columns(keywords, compute_id, history)
    return [Contacts(s, layout) for s in read_dump(path)]


def read_contact_steps(path, keywords, compute_id: str = "contacts", history=HISTORY) -> dict[int, Contacts]:
    """The snapshots of such a file by step (a later snapshot of a step wins)."""
    return {c.step: c for c in read_contacts(path, keywords, compute_id, history)}


def read_last_contacts(path, keywords, compute_id: str = "contacts", history=HISTORY) -> Contacts:
    """The last snapshot of such a file (a `write_dump ... local` file has one)."""
    snaps = read_contacts(path, keywords, compute_id, history)
    if not snaps:
        raise ValueError(f"{path}: no snapshot")
    return snaps[-1]


def touching_pairs(x, radius, box, periodic, counted=None) -> int:
    """The number of touching pairs of a packing: i < j with |x_i - x_j| < R_i + R_j, squared as
    the pair loops test it (r^2 < (R_i + R_j)^2), the minimum image along the `periodic` axes of
    `box` ((3, 2): lo hi per axis; a dump's Snapshot.box and Snapshot.periodic).  `counted`: a
    boolean mask of the grains whose pairs count; a pair of two grains outside it is left out
    (the shear decks' wall grains, whose own pairs `neigh_modify exclude` keeps out of the
    neighbour lists).  numpy, independent of LIGGGHTS's lists: the grains sorted by x, each block
    of them tested against the grains after it within 2 max(R) in x of the block, each pair once
    (a pair through a periodic x from the block of the grain near lo, whose window reaches round
    to the grains near hi)."""
    if len(periodic) != 3:
        raise ValueError(f"touching_pairs: periodic needs a flag per axis (got {periodic!r}; a dump without "
                         "boundary flags in its BOX BOUNDS line gives none)")
    x = np.asarray(x, dtype=float).reshape(-1, 3)
    order = np.argsort(x[:, 0], kind="stable")
    x = x[order]
    radius = np.asarray(radius, dtype=float)[order]
    n = len(x)
    counted = np.ones(n, dtype=bool) if counted is None else np.asarray(counted, dtype=bool)[order]
    box = np.asarray(box, dtype=float)[:, :2]
    length = box[:, 1] - box[:, 0]
    wrap = np.array(periodic, dtype=bool)
    reach = 2. * radius.max() if n else 0.
    rows = 256
    total = 0
    for start in range(0, n, rows):
        i = np.arange(start, min(start + rows, n))
        near = (x[:, 0] >= x[i[0], 0] - reach) & (x[:, 0] <= x[i[-1], 0] + reach)
        if wrap[0]:
            near |= x[:, 0] - length[0] >= x[i[0], 0] - reach
        j = np.flatnonzero(near)
        j = j[j > i[0]]
        d = x[i, None, :] - x[None, j, :]
        d[..., wrap] -= length[wrap] * np.round(d[..., wrap] / length[wrap])
        rsq = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
        radsum = radius[i, None] + radius[None, j]
        touching = (rsq < radsum * radsum) & (j[None, :] > i[:, None])
        touching &= counted[i, None] | counted[None, j]
        total += int(np.count_nonzero(touching))
    return total
