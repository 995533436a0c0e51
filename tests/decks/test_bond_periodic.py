"""A bond across a periodic boundary and a rank boundary at once is decided
like the same bond away from both (docs/reliability.md).

The two bonded grains of in.bond (they bond by freezing, then fix move pulls
grain 2 in tension or shear until the bond breaks) are placed
- "inside": in the middle of a box periodic in x, on 1 rank (the reference);
- "straddle": with the periodic boundary x = +-L/2 between them, on 1 rank
  (periodic images only) and on 2 ranks split at x = 0 and at the periodic
  boundary (each grain on its own rank, each rank holding the other grain as
  a periodic ghost: two copies of the pair on two ranks, each updating the
  bond overlap of Eq. 5 from its own image of the positions).

Formation (the step, the bond overlap it starts with), the force history of
the loading, and the break (step, mode) must agree with the reference: the
formation and melting updates take the same inputs on both copies (the two
melt changes, summed in either order, and the solid overlap), breaks are
decided once and applied to every copy (MeltableBonds::synchronise_breaks).
The straddling pair runs with and without an atom map (atom_map 0: a deck
without atom_modify map; synchronise_breaks then finds the grains of a
broken pair by a pass over the tags instead of atom->map).
The positions of a periodic image carry the box length, rounded: the forces
may differ by round-off, bounded here by 1e-9 of the largest force."""
import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.dump import read_steps
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.drivers.run import run_deck
from test_bond_breakage import D0, DECK, DELTA, DT, LOADS, MU, NFREEZE, R, SIGMA_U, read_events

HALF_BOX = 5.0
X = R - DELTA / 2                      # half the centre distance


def grains(where):
    if where == "inside":
        return [Grain(1, 2 * R, 1.0, -X, 0, 0), Grain(1, 2 * R, 1.0, X, 0, 0)]
    # grain 2 just right of -L/2: its periodic image at +L/2 + X sits right of grain 1 at +L/2 - X
    return [Grain(1, 2 * R, 1.0, HALF_BOX - X, 0, 0), Grain(1, 2 * R, 1.0, -HALF_BOX + X, 0, 0)]


def run_pair(case, where, nranks, atom_map=1):
    wd = workdir(f"bond_periodic.{case}.{where}.{nranks}.map{atom_map}")
    write_data(str(wd / "grains.data"), grains(where), ((-HALF_BOX, HALF_BOX), (-1.5, 1.5), (-1.5, 1.5)), ntypes=2)
    load, nload = LOADS[case]
    (wd / "load.in").write_text(load + "\n")
    v = dict(data="grains.data", melt=D0, sink=-1.0, dt=DT, nfreeze=NFREEZE, nload=nload, every=10,
             s11=SIGMA_U, s12=SIGMA_U, s21=SIGMA_U, s22=SIGMA_U, rest=1.0, mu=MU, load="load.in",
             state="state", contacts="contacts", events="events", bx="p", atom_map=atom_map)
    blocks, _, _ = run_deck(DECK, nranks, wd, v)
    state = read_steps(wd / "state")
    forces = np.array([np.concatenate([snap[c] for c in ("fx", "fy", "fz", "tqx", "tqy", "tqz")])
                       for _, snap in sorted(state.items())])
    return dict(events=read_events(wd / "events"), forces=forces, steps=sorted(state))


@pytest.mark.parametrize("case", ["tension", "shear"])
def test_bond_across_periodic_and_rank_boundary(case):
    ref = run_pair(case, "inside", 1)
    kinds = [e[3] for e in ref["events"]]
    assert kinds[0] == "formed" and kinds[-1] == case, ref["events"]          # it forms, then breaks in this mode
    scale = np.abs(ref["forces"]).max()
    for nranks, atom_map in ((1, 1), (2, 1), (1, 0), (2, 0)):
        got = run_pair(case, "straddle", nranks, atom_map)
        assert got["steps"] == ref["steps"]
        # the same events at the same steps (formation, break and its mode), each reported once
        assert [(e[0], e[3]) for e in got["events"]] == [(e[0], e[3]) for e in ref["events"]], \
            (nranks, atom_map, got["events"])
        diff = np.abs(got["forces"] - ref["forces"]).max()
        assert diff <= 1e-9 * scale, (nranks, atom_map, diff / scale)
