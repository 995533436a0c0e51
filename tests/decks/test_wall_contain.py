"""fix wall/shear/spring contain yes (docs/fix_wall_shear_spring.md): the
centre plane of a wall's grains pushes on the solid core of a gouge grain.

One gouge grain (d = 0.9) molten to a core of radius R - D = 0.05 sits over a
hollow between four top-wall grains (d = 1, square lattice of spacing 1: the
hollow lets a sphere of radius 0.207 through) and is pushed toward the top
wall by a constant force F0 (fix addforce), damped by fix viscous.
- contain no: the core passes between the wall grains and the fix stops the
  run with its error naming the grain.
- contain yes: the grain comes to rest on the plane with the Hertz overlap of
  a sphere of radius R_s on a plane, delta = (F0 / (E* sqrt(R_s)))^(2/3),
  E* = 4/3 E / (2 (1 - nu^2)) (an independent closed form), the wall counts
  one contained grain, stores E* sqrt(R_s) 2/5 delta^(5/2), and carries the
  reaction F0 as its normal stress F0/A."""
import math

import pytest

from lmprun import expect_error, workdir
from meltable_post.readers.dump import read_last
from meltable_post.readers.outputs import WALL_SHEAR_SPRING
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck
from test_wall_spring import NX, NZ

WALL = WALL_SHEAR_SPRING.of("wall")
DECK = REPO / "tests" / "decks" / "in.wall_spring"
R, CORE, F0, Y_TOP = 0.45, 0.05, 1.0, 6.0
E, NU = 1.0e4, 0.3
E_STAR = 4 / 3 * E / (2 * (1 - NU**2))
AREA = NX * NZ


def write_inputs(wd):
    g = [Grain(2, 1.0, 1.0, ix + 0.5, 0.5, iz + 0.5) for ix in range(NX) for iz in range(NZ)]
    g.append(Grain(1, 2 * R, 1.0, 5.0, Y_TOP - 1.0, 3.0))           # over the hollow at x = 5, z = 3
    g += [Grain(3, 1.0, 1.0, ix + 0.5, Y_TOP, iz + 0.5) for ix in range(NX) for iz in range(NZ)]
    write_data(str(wd / "walls.data"), g, ((0, NX), (-0.5, 8.0), (0, NZ)), ntypes=3)
    (wd / "extra.in").write_text(
        "run 0\n"
        f"set group gouge property/atom meltThickness {R - CORE!r}\n"
        f"fix push gouge addforce 0.0 {F0!r} 0.0\n"
        "fix damp gouge viscous 2.0\n")


def deck(contain):
    text = DECK.read_text()
    line = "fix wall top wall/shear/spring sigma ${sigma} kd ${kd} vd ${vd} etad ${etad} mass ${mass} bottom bottom gouge gouge"
    assert line in text
    text = text.replace(line, line + f" contain {contain}")
    text = text.replace("thermo_style    custom step", "thermo_style    custom step "
                        + WALL.refs("contained", "contain_energy", "sigma_yy", "gap"))
    return text + ("write_dump gouge custom final id y modify format \"%d %.17g\"\n")


VARS = dict(data="walls.data", kd=0.04, etad=0.0, mass=1.0e9, vd=0.0, sigma=0.0, v0=0.0, dt=2e-4,
            nsteps=150000, every=5000, extra="extra.in")        # the melt drag of the wall contacts: 0.05 per time unit


def test_molten_grain_passes_between_the_wall_grains_without_containment():
    expect_error("wall_contain/no", deck("no"), ["fix wall/shear/spring", "gouge grain", "passed through a wall"],
                 VARS, setup=write_inputs)


def test_contained_grain_rests_on_the_plane_with_the_hertz_overlap():
    wd = workdir("wall_contain/yes")
    write_inputs(wd)
    (wd / "in.deck").write_text(deck("yes"))
    blocks, _, _ = run_deck(wd / "in.deck", 1, wd, VARS)
    th = blocks[-1]
    y = read_last(wd / "final")["y"][0]
    y_top = 0.5 + th[WALL("gap")][-1]                     # the bottom wall's centre plane is y = 0.5
    delta = (F0 / (E_STAR * math.sqrt(CORE))) ** (2 / 3)
    assert y + CORE - y_top == pytest.approx(delta, rel=1e-4)
    assert th[WALL("contained")][-1] == 1
    assert th[WALL("contain_energy")][-1] == pytest.approx(0.4 * E_STAR * math.sqrt(CORE) * delta**2.5, rel=1e-3)
    assert th[WALL("sigma_yy")][-1] == pytest.approx(F0 / AREA, rel=1e-4)
