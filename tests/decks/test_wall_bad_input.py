"""Bad input to fix wall/shear/spring stops with an ERROR naming the command,
the keyword and what is allowed."""
import pytest

from lmprun import expect_error, workdir
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck
from test_wall_spring import walls_only

DECK_TMPL = (REPO / "tests" / "decks" / "in.wall_spring").read_text()
GOOD = "fix wall top wall/shear/spring sigma ${sigma} kd ${kd} vd ${vd} etad ${etad} mass ${mass} bottom bottom gouge gouge"

CASES = {
    "zero_kd": (GOOD.replace("kd ${kd}", "kd 0.0"), ["fix wall/shear/spring", "kd", "allowed: > 0"]),
    "negative_kd": (GOOD.replace("kd ${kd}", "kd -1.0"), ["kd", "allowed: > 0"]),
    "negative_sigma": (GOOD.replace("sigma ${sigma}", "sigma -1.0"), ["sigma", "allowed: >= 0"]),
    "negative_etad": (GOOD.replace("etad ${etad}", "etad -0.1"), ["etad", "allowed: >= 0"]),
    "zero_mass": (GOOD.replace("mass ${mass}", "mass 0"), ["mass", "allowed: > 0"]),
    "missing_kd": (GOOD.replace("kd ${kd} ", ""), ["needs sigma, kd, vd, bottom and gouge"]),
    "unknown_keyword": (GOOD + " colour red", ["unknown keyword 'colour'", "allowed"]),
    "bad_number": (GOOD.replace("vd ${vd}", "vd fast"), ["vd 'fast' is not a number"]),
    "missing_group": (GOOD.replace("bottom bottom", "bottom floor"), ["bottom group 'floor' does not exist"]),
    "empty_wall": ("region far block 100 101 100 101 100 101 units box\ngroup nobody region far\n" + GOOD.replace("fix wall top", "fix wall nobody"),
                   ["wall group 'nobody' is empty"]),
    "wall_overlaps_gouge": (GOOD.replace("gouge gouge", "gouge all"),
                            ["overlaps the gouge or bottom group"]),
    "heat_loss_without_heat_fix": (GOOD + " heat_loss yes", ["heat_loss yes needs fix melt/layer"]),
    "bad_heat_loss": (GOOD + " heat_loss maybe", ["heat_loss 'maybe'", "allowed: yes, no"]),
    "bad_heat_loss_temperature": (GOOD + " heat_loss_temperature top",
                                  ["fix wall/shear/spring", "heat_loss_temperature 'top'", "allowed: mean, face"]),
}


def deck_with(line, boundary="p f p"):
    return (DECK_TMPL.replace(GOOD, line).replace("boundary        p f p", f"boundary        {boundary}"))


VARS = dict(data="walls.data", kd=0.04, etad=0.0, mass=2.0, vd=0.0, sigma=0.0, v0=0.0, dt=5e-4,
            nsteps=10, every=10, extra="extra.in")


def write_inputs(wd):
    walls_only(wd / "walls.data")
    (wd / "extra.in").write_text("")


def check(name, text, expected):
    expect_error(f"wall_bad_input/{name}", text, expected, VARS, setup=write_inputs)



PERIODIC_NORMAL = ["periodic in x (shear) and z", "bounded in y"]


def catalogue():
    """The cases for docs/errors.md (tests/decks/errors_catalogue.py)."""
    good = deck_with(GOOD)
    for name in sorted(CASES):
        line, expected = CASES[name]
        yield dict(command="fix wall/shear/spring", case=name, deck=deck_with(line), good=good, expected=expected,
                   variables=VARS, setup=write_inputs)
    yield dict(command="fix wall/shear/spring", case="periodic_normal", deck=deck_with(GOOD, boundary="p p p"),
               good=good, expected=PERIODIC_NORMAL, variables=VARS, setup=write_inputs)


@pytest.mark.parametrize("name", sorted(CASES))
def test_error(name):
    line, expected = CASES[name]
    check(name, deck_with(line), expected)


def test_normal_must_be_the_bounded_direction():
    # periodic in y: the normal is not the non-periodic direction
    check("periodic_normal", deck_with(GOOD, boundary="p p p"), PERIODIC_NORMAL)


def test_good_deck_runs():
    wd = workdir("wall_bad_input/good")
    write_inputs(wd)
    (wd / "in.deck").write_text(deck_with(GOOD))
    _, out, proc = run_deck(wd / "in.deck", 1, wd, VARS, timeout=120)
    assert proc.returncode == 0, out[-2000:]
