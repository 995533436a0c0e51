"""Restart of the fault shear cell across rank counts: a restart file written
on 2 MPI ranks, read on 1 and on 4 (and on 2).

Run A (2 ranks): read_data, N1 steps, write_restart, N2 more steps.
Runs B1, B2, B4 (1, 2, 4 ranks): read_restart, the same deck body, N2 steps.
The deck body is the shipped examples/shear_cell/in.shear_cell after its
read_data, up to its run (split_deck), with a thermo line that prints every
global output of fix melt/layer and fix wall/shear/spring (by name,
meltable_post.readers.outputs) and the clusters of compute cluster/bond.  The run
melts and welds grains from step ~200 (theta_m - theta_0 = 0.01), so at the
restart (N1 = 1,000) grains are hot and molten, 27 bonds hold in 7
clusters, bonds have been formed, melted and broken, and the wall and
driver have moved.

Oracles:
- every piece of state comes back: the thermo row at the first step after
  the read (step N1, printed by the setup of B's run) equals the last row
  before the write (A's step N1) for every output but three: temperatures,
  melt fraction, latent and sensible heat, the energy-ledger totals, bond
  counts, melt contacts and bond-event counters, clusters, kinetic energy,
  wall and driver position, velocity, work, heat lost, dashpot heat, and
  the time (B resets its step to N1 before the run, as the shipped deck does
  when it resumes: LIGGGHTS 3.8.0 restarts `time` at 0 after read_restart
  otherwise).  A row is a sum over grains or contacts in the order of the
  rank layout, so equal means to ROW_REL = 1e-12 of the value (measured:
  at most 3.4e-15; counts exactly).  The three are the wall's force outputs
  (tau, tau/sigma, sigma_yy): the setup of a run evaluates the contact
  forces anew and they differ from the end-of-step values by 5 % (tau) in
  any run split in two, on any rank count (A's own two rows at N1 do); they
  are compared with A's setup row after its write_restart, to the same
  1e-12 (measured: at most 3.2e-15);
- the continuation: B's final per-atom state (x, v, Temp, meltThickness by
  column name) agrees with A's after N2 = 1,000 steps to CONT_BOUND = 1e-8
  of each quantity's scale (as tests/decks/test_rank_invariance.py: the
  only difference is round-off of the rank layout, measured up to ~1e-11
  after 1,000 steps; a lost piece of state shows at once: with the grain
  temperatures zeroed after the read, x differs by 0.17 grain diameters);
- written and read on 2 ranks, the continuation is A's bit for bit.
  A 1-rank write read on 1 rank is bit for bit the same run
  (tests/decks/test_shear_cell_restart.py, not repeated here).
"""
import re

import numpy as np
import pytest

from meltable_post.readers.dump import read_last
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING
from meltable_post.drivers.run import run_deck
from shear_cell import DECK, HEAT, WALL, prepare, write_params
from test_rank_invariance import state_differences

N1, N2 = 1000, 1000
WRITER = 2
READERS = (1, 2, 4)
ROW_REL = 1e-12
CONT_BOUND = 1e-8
RUN_MARKER = "# ---- the run:"

# the wall's force outputs, which the setup of a run evaluates anew: compared
# with A's own setup row
SETUP_OUTPUTS = (WALL("tau"), WALL("tau_over_sigma"), WALL("sigma_yy"))


def split_deck(text):
    """(head, body) of the shear-cell deck: head up to its read_data, body
    from there to the run: the final block that starts with RUN_MARKER when
    the deck has one (a deck that runs in chunks of restart_every steps),
    else the last `run` line."""
    m = re.search(r"^read_data\s+\$\{data\}[ \t]*\n", text, re.M)
    assert m, "no read_data ${data} line in the deck"
    head, body = text[:m.start()], text[m.end():]
    if RUN_MARKER in body:
        body = body[:body.index(RUN_MARKER)]
    else:
        body, last = body.rstrip("\n").rsplit("\n", 1)
        assert last.split()[0] == "run", last
    assert not re.search(r"^\s*run\s", body, re.M), "a run left in the deck body"
    return head, body.rstrip("\n") + "\n"


def thermo_all():
    """A thermo line with every fix output (by name) and the clusters, full precision."""
    return ("thermo_style custom step time c_ke_gouge c_cl[1] c_cl[2] "
            f"{HEAT.refs(*MELT_LAYER.names)} {WALL.refs(*WALL_SHEAR_SPRING.names)}\n"
            "thermo_modify format float %.17g norm no lost error\n")


FINAL = ("write_dump all custom {state} id x y z vx vy vz f_Temp f_meltThickness modify sort id "
         "format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n")


def reader_deck(head, body, state):
    """read_restart in place of read_data; the head's variables (not its
    box, units or jumps), the deck body, N2 steps."""
    variables = "".join(l + "\n" for l in head.splitlines()
                        if l.split()[:1] in (["variable"], ["include"]))
    return (variables + "atom_modify map array\nprocessors * 1 *\nread_restart cell.restart\n"
            "newton off\ncommunicate single vel yes\n" + body + thermo_all()
            + f"reset_timestep {N1}\nrun {N2}\n" + FINAL.format(state=state))


@pytest.fixture(scope="module")
def runs():
    wd, geo = prepare("restart_ranks")
    write_params(wd / "params.in", {"theta_m": 0.01}, N1 + N2, 100, N1 + N2, G=1.0, M=0.5, h_over_delta=3.0)
    head, body = split_deck(DECK.read_text())
    (wd / "in.A").write_text(head + "read_data ${data}\n" + body + thermo_all() + f"run {N1}\n"
                             "write_restart cell.restart\n" + f"run {N2}\n" + FINAL.format(state="state.A"))
    # ledger yes: every output of fix melt/layer, the ledger's items too
    variables = {"params": "params.in", "restart_every": 0, "ledger": "yes"}
    a, _, _ = run_deck(wd / "in.A", WRITER, wd, dict(variables, data="prepared.data", out="A"), log="log.A")
    out = {"A": (a, read_last(wd / "state.A"))}
    for n in READERS:
        (wd / f"in.B{n}").write_text(reader_deck(head, body, f"state.B{n}"))
        b, _, _ = run_deck(wd / f"in.B{n}", n, wd, dict(variables, out=f"B{n}"), log=f"log.B{n}")
        out[n] = (b, read_last(wd / f"state.B{n}"))
    return geo, out


def test_split_deck_cuts_at_the_run_marker():
    head, body = split_deck(DECK.read_text())
    chunked = DECK.read_text().rstrip("\n").rsplit("\n", 1)[0] + (
        f"\n\n{RUN_MARKER} chunks of restart_every steps ----\nvariable chunk_end equal step+100\n"
        "run ${chunk_end} upto\nwrite_restart ${out}.restart\nlabel end_of_deck\n")
    head2, body2 = split_deck(chunked)
    assert (head2, body2) == (head, body)
    assert "read_data" not in body and "thermo_style" in body and "fix heat" in body


def test_restart_holds_melt_bonds_and_motion(runs):
    _, out = runs
    a = out["A"][0][0]
    assert a["Step"][-1] == N1
    for name in ("melt_fraction", "bonds", "bonds_formed", "bonds_melted", "heat_generated"):
        assert a[HEAT(name)][-1] > 0, name
    assert a[HEAT("bonds_broken_tension")][-1] + a[HEAT("bonds_broken_shear")][-1] > 0
    assert a[WALL("wall_x")][-1] != 0 and a[WALL("driver_work")][-1] != 0 and a[WALL("heat_lost")][-1] > 0


def compare_rows(before, after, columns):
    bad = []
    for col in columns:
        x, y = before[col], after[col]
        if abs(x - y) > ROW_REL * abs(x):
            bad.append(f"{col}: {x!r} before, {y!r} after")
    return bad


@pytest.mark.parametrize("nranks", READERS)
def test_every_output_comes_back(runs, nranks):
    _, out = runs
    a_first, a_second = out["A"][0]
    b = out[nranks][0][0]
    assert a_first["Step"][-1] == b["Step"][0] == a_second["Step"][0] == N1
    before = {c: a_first[c][-1] for c in a_first}
    setup = {c: a_second[c][0] for c in a_second}
    after = {c: b[c][0] for c in b}
    state = [c for c in b if c not in SETUP_OUTPUTS and c != "Step"]
    assert len(state) == 4 + len(MELT_LAYER.names) + len(WALL_SHEAR_SPRING.names) - len(SETUP_OUTPUTS)
    bad = compare_rows(before, after, state) + compare_rows(setup, after, SETUP_OUTPUTS)
    assert not bad, f"read on {nranks} ranks:\n" + "\n".join(bad)


@pytest.mark.parametrize("nranks", READERS)
def test_continuation_within_round_off(runs, nranks):
    geo, out = runs
    diff = state_differences(out["A"][1], out[nranks][1], geo)
    print(f"written on {WRITER}, read on {nranks} ranks, {N2} steps on: {diff}")
    assert out[nranks][1].step == out["A"][1].step == N1 + N2
    for name, value in diff.items():
        assert value < CONT_BOUND, f"{name}: differs by {value:.3g} of its scale"


def test_same_rank_count_is_bit_for_bit(runs):
    """Written and read on 2 ranks: the same rank layout, the same sums: the
    per-atom continuation is A's bit for bit (1 rank:
    test_shear_cell_restart.py).  The global totals are sums of per-rank
    parts accumulated over the steps, whose split differs after the read:
    equal to ROW_REL (measured: 1e-14)."""
    _, out = runs
    a, b = out["A"][1], out[WRITER][1]
    assert a.columns == b.columns
    np.testing.assert_array_equal(a.data, b.data)
    ta, tb = out["A"][0][1], out[WRITER][0][0]
    np.testing.assert_array_equal(ta["Step"], tb["Step"])
    for col in ta:
        np.testing.assert_allclose(tb[col], ta[col], rtol=ROW_REL, atol=0, err_msg=col)
