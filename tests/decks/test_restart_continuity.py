"""Restart continuity (nothing is lost): a sheared shear cell with melt,
heat and bonds runs n1 steps, writes a restart, runs n2 more (run A); run B
reads that restart and runs the same n2 steps.  Positions, velocities, spins,
temperature, melt thickness and molten volume must agree bit for bit, and so
must the fix's cumulative outputs (heat generated, bonds formed) -- the
restart carries the contact history (tangential springs, bond overlaps),
the per-atom heat state and the fix's counters.  On 1 rank bit for bit.  On
2 ranks read_restart orders the atoms differently, so forces are summed in
another order and round-off (1e-16) grows to about 1e-13 over the n2 steps;
the test allows 1e-9 of each column's scale, far below what any lost piece
of state (a spring, a bond, a temperature) would cause.  Threshold events
amplify round-off in jumps, not smoothly: a contact or a bond that forms
between the two runs' last bits gets a dashpot ~ sqrt(a) of its tiny radius
(stock Hertz damping, and since session 2 the bond dashpots too).  Measured
on 2 ranks (thermo every 10 steps): the kinetic-energy difference sits at
1e-15 until about 260 steps after the restart, jumps to 2e-13, then to 2e-9
at about 480 steps, with the same counts of bonds and breaks; so n2 = 250."""
import numpy as np
import pytest

from lmprun import workdir
from meltable_post.readers.dump import read_last
from meltable_post.readers.outputs import MELT_LAYER
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import prepare_shear_cell, run_deck

HERE = REPO / "tests" / "decks"
HEAT = MELT_LAYER.of("heat")         # fix melt/layer of in.restart_setup
N1, N2 = 3000, 250


@pytest.fixture(scope="module")
def prepared():
    wd = workdir("restart.prepare")
    prepare_shear_cell(wd, seed=3)
    return wd / "prepared.data"


@pytest.mark.parametrize("nranks", [1, 2])
def test_restart_continues_exactly(prepared, nranks):
    wd = workdir(f"restart.{nranks}")
    ba, _, _ = run_deck(HERE / "in.restart_write", nranks, wd,
                        {"deckdir": HERE, "data": prepared, "n1": N1, "n2": N2, "restart": "r.restart",
                         "state": "stateA"}, log="log.A")
    bb, _, _ = run_deck(HERE / "in.restart_read", nranks, wd,
                        {"deckdir": HERE, "n2": N2, "restart": "r.restart", "state": "stateB"}, log="log.B")
    sa, sb = read_last(wd / "stateA"), read_last(wd / "stateB")
    assert sa.columns == sb.columns
    a, b = sa.data, sb.data
    at_restart = ba[-2]
    assert at_restart[HEAT("bonds")][-1] > 0 and at_restart[HEAT("melt_fraction")][-1] > 0   # bonds and melt exist
    if nranks == 1:
        np.testing.assert_array_equal(a, b)
        for col in map(HEAT, ("mean_temp", "melt_fraction", "heat_generated", "bonds", "bonds_formed")):
            np.testing.assert_array_equal(ba[-1][col], bb[-1][col])
    else:
        np.testing.assert_array_equal(sa["id"], sb["id"])
        scale = np.abs(a).max(axis=0) + 1e-300
        assert (np.abs(a - b).max(axis=0) <= 1e-9 * scale).all(), np.abs(a - b).max(axis=0) / scale
        for col in map(HEAT, ("mean_temp", "melt_fraction", "heat_generated")):
            np.testing.assert_allclose(ba[-1][col], bb[-1][col], rtol=1e-9)
        for col in map(HEAT, ("bonds", "bonds_formed")):     # counts: at most a bond that formed a step apart
            assert np.abs(ba[-1][col] - bb[-1][col]).max() <= 1


def test_restart_between_heat_steps_continues_exactly(prepared):
    """fix melt/layer every 7: the restart at step N1 (not a multiple of 7)
    carries the heat gathered since the last heat step (heatPending,
    heatSinkPending), and run B continues run A bit for bit (1 rank)."""
    assert N1 % 7 != 0
    wd = workdir("restart.every")
    extra = {"deckdir": HERE, "n2": N2, "restart": "r.restart", "melt_extra": "every 7"}
    ba, _, _ = run_deck(HERE / "in.restart_write", 1, wd, dict(extra, data=prepared, n1=N1, state="stateA"),
                        log="log.A")
    bb, _, _ = run_deck(HERE / "in.restart_read", 1, wd, dict(extra, state="stateB"), log="log.B")
    assert ba[-2][HEAT("heat_pending")][-1] > 0 and ba[-2][HEAT("melt_fraction")][-1] > 0
    np.testing.assert_array_equal(read_last(wd / "stateA").data, read_last(wd / "stateB").data)
    for col in map(HEAT, ("mean_temp", "melt_fraction", "heat_generated", "heat_pending", "bonds")):
        np.testing.assert_array_equal(ba[-1][col], bb[-1][col])


def test_restart_of_another_state_version_is_refused(prepared):
    """A restart whose fix melt/layer state carries another version (here version 2, written by
    session 4 without the stiffness-change item) stops with the fix's ERROR, not a misread."""
    import struct
    from lmprun import first_error
    wd = workdir("restart.version")
    run_deck(HERE / "in.restart_write", 1, wd, {"deckdir": HERE, "data": prepared, "n1": 10, "n2": 10,
                                                "restart": "r.restart", "state": "stateA"}, log="log.A")
    blob = (wd / "r.restart").read_bytes()
    header = struct.pack("dd", 5.0, 13.0)           # fix melt/layer: version 5, 13 values
    assert blob.count(header) == 1
    (wd / "old.restart").write_bytes(blob.replace(header, struct.pack("dd", 2.0, 13.0)))
    deck = (HERE / "in.restart_read").read_text()
    proc, error, text = first_error("restart.version.read", deck, {"deckdir": HERE, "n2": 10,
                                                                   "restart": wd / "old.restart", "state": "s"})
    assert proc.returncode != 0 and error, text[-2000:]
    assert "fix melt/layer: the restart file holds another version of this fix's state" in error


def test_restart_of_state_versions_3_and_4_is_read(prepared):
    """Restart files of the fix's state versions 3 (the 11 first sums, without the record of
    steps run with ledger no) and 4 (with the record, without version 5's viscous heat) are
    read: the runs from them are the run from the version-5 file, bit for bit, in the grains'
    state and in the fix's cumulative sums, outputs 16 and 18 included (read there, so their
    check passes); output 20 of version 4 counts from the restart on, with a warning that says
    so.  Both files are the version-5 one with values cut out (the block's size, the header)."""
    import struct
    wd = workdir("restart.version3")
    ba, _, _ = run_deck(HERE / "in.restart_write", 1, wd, {"deckdir": HERE, "data": prepared, "n1": N1, "n2": N2,
                                                           "restart": "r.restart", "state": "stateA"}, log="log.A")
    sums = ("heat_generated", "bonds_formed", "melt_elastic_release", "stiffness_elastic_release")
    for name in sums + ("viscous_heat",):
        assert ba[-2][HEAT(name)][-1] != 0, name       # at the restart: something to carry
    # the fix's block: an int (its size in bytes), then version, count and the values, doubles
    n_sums, d = 12, 8
    blob = (wd / "r.restart").read_bytes()
    header = struct.pack("dd", 5.0, n_sums + 1)
    at = blob.index(header)
    sums_at, end = at + 2 * d, at + 2 * d + (n_sums + 1) * d
    assert blob.count(header) == 1 and struct.unpack("i", blob[at - 4:at])[0] == (n_sums + 3) * d
    assert struct.unpack("d", blob[end - d:end])[0] == 1.0      # the record: every step with ledger yes
    eleven = blob[sums_at:sums_at + 11 * d]
    v3 = blob[:at - 4] + struct.pack("i", 13 * d) + struct.pack("dd", 3.0, 11) + eleven + blob[end:]
    v4 = blob[:at - 4] + struct.pack("i", 14 * d) + struct.pack("dd", 4.0, 12) + eleven + blob[end - d:]
    (wd / "v3.restart").write_bytes(v3)
    (wd / "v4.restart").write_bytes(v4)
    runs = {}
    for name, restart in (("B5", "r.restart"), ("B4", "v4.restart"), ("B3", "v3.restart")):
        blocks, _, _ = run_deck(HERE / "in.restart_read", 1, wd, {"deckdir": HERE, "n2": N2, "restart": restart,
                                                                  "state": f"state{name}"}, log=f"log.{name}")
        runs[name] = blocks[-1]
    # the older files are read with a warning that says what they cannot tell
    assert "state of version 3" in (wd / "log.B3").read_text()
    assert "state of version 4" in (wd / "log.B4").read_text()
    assert "state of version" not in (wd / "log.B5").read_text()
    for name in ("B3", "B4", "B5"):
        np.testing.assert_array_equal(read_last(wd / f"state{name}").data, read_last(wd / "stateA").data)
        for col in sums:
            np.testing.assert_array_equal(runs[name][HEAT(col)], ba[-1][HEAT(col)])
    viscous = HEAT("viscous_heat")
    np.testing.assert_array_equal(runs["B5"][viscous], ba[-1][viscous])
    np.testing.assert_allclose(runs["B4"][viscous], ba[-1][viscous] - ba[-2][viscous][-1], rtol=1e-12, atol=1e-15)


def test_contact_output_changes_nothing_computed(prepared):
    """`contact_output yes` keeps every slot in LIGGGHTS's per-contact history (a copy for compute
    pair/gran/local) beside the bond records: what is computed does not change.  The run above with
    and without it agrees bit for bit (bonds and melt present, 1 rank), and the restart written with
    it continues exactly."""
    runs = {}
    for flag in ("no", "yes"):
        wd = workdir(f"restart.output.{flag}")
        ba, _, _ = run_deck(HERE / "in.restart_write", 1, wd,
                            {"deckdir": HERE, "data": prepared, "n1": N1, "n2": N2, "restart": "r.restart",
                             "state": "stateA", "contact_output": flag}, log="log.A")
        run_deck(HERE / "in.restart_read", 1, wd, {"deckdir": HERE, "n2": N2, "restart": "r.restart",
                                                   "state": "stateB", "contact_output": flag}, log="log.B")
        runs[flag] = (read_last(wd / "stateA"), ba[-1], read_last(wd / "stateB"))
    (a_no, th_no, _), (a_yes, th_yes, b_yes) = runs["no"], runs["yes"]
    assert th_yes[HEAT("bonds")][-1] > 0 and th_yes[HEAT("bonds_formed")][-1] > 0
    np.testing.assert_array_equal(a_no.data, a_yes.data)
    for col in map(HEAT, ("mean_temp", "melt_fraction", "heat_generated", "bonds", "bonds_formed")):
        np.testing.assert_array_equal(th_no[col], th_yes[col])
    np.testing.assert_array_equal(a_yes.data, b_yes.data)
