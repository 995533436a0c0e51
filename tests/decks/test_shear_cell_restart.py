"""Restart continuity of the fault shear cell (fix wall/shear/spring +
fix melt/layer + pair gran model meltable): the wall and driver state
(displacements, velocity, driver work, dashpot heat, heat lost) and the
heat state survive a restart.  Run A: n1 steps, write_restart, n2 steps.
Run B: read_restart, the same deck body, n2 steps.  Final per-atom state
and the wall's outputs must agree bit for bit on 1 rank."""
import numpy as np

from meltable_post.readers.dump import read_last
from meltable_post.drivers.run import run_deck
from meltable_post.drivers.sweep_plan import DECK_RUN_MARK
from shear_cell import DECK, HEAT, WALL, prepare, write_params

N1, N2 = 3000, 2000


def split_deck():
    """The deck before read_data, and its body from read_data to its own run."""
    text = DECK.read_text()
    head, body = text.split("read_data       ${data}\n")
    body, run = body.split("\n" + DECK_RUN_MARK, 1)
    assert "\nrun " in run and "\nrun " not in body
    return head, body + "\n"


def test_restart_continues_exactly():
    wd, geo = prepare("shear_cell_restart")
    write_params(wd / "params.in", {"dt": 5e-4}, N2, 100, 100000, G=1.0, M=0.8, h_over_delta=0.3)
    head, body = split_deck()
    final = ("write_dump all custom {state} id x y z vx vy vz f_Temp f_meltThickness modify sort id "
             "format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n")
    (wd / "in.A").write_text(head + "read_data ${data}\n" + body + f"run {N1}\nwrite_restart cell.restart\n"
                             + "run ${nsteps}\n" + final.format(state="stateA"))
    (wd / "in.B").write_text("variable out index shear_cell\ninclude ${params}\natom_modify map array\n"
                             "processors * 1 *\n"
                             "read_restart cell.restart\nnewton off\ncommunicate single vel yes\n"
                             + body + "run ${nsteps}\n" + final.format(state="stateB"))
    ba, _, _ = run_deck(wd / "in.A", 1, wd, {"data": "prepared.data", "params": "params.in", "out": "A"},
                        log="log.A")
    bb, _, _ = run_deck(wd / "in.B", 1, wd, {"params": "params.in", "out": "B"}, log="log.B")
    a, b = read_last(wd / "stateA"), read_last(wd / "stateB")
    assert a.columns == b.columns
    np.testing.assert_array_equal(a.data, b.data)
    ta, tb = ba[-1], bb[-1]
    assert ta[WALL("wall_x")][-1] != 0.0               # the wall moved before the restart
    for col in (*map(WALL, ("driver_x", "wall_x", "wall_vx", "driver_work", "heat_lost")),
                HEAT("heat_generated"), "theta_ha"):
        np.testing.assert_array_equal(ta[col], tb[col], err_msg=col)
