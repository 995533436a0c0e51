"""Bad input to fix shear/periodic/spring stops with an ERROR naming the
command, the keyword and what is allowed (1 and 2 ranks)."""
import pytest

from lmprun import expect_error, expect_good_deck_runs
from meltable_post.base.launch import REPO

DECK = (REPO / "tests" / "decks" / "in.periodic_lattice").read_text()
GOOD = "sigma 1 kd 1 vd 0.1 mass 1 response 1 modulus 100"
STYLE = "fix shear/periodic/spring"

CASES = {
    "zero_kd": (GOOD.replace("kd 1", "kd 0"), [STYLE, "kd", "allowed: > 0"]),
    "negative_sigma": (GOOD.replace("sigma 1", "sigma -1"), ["sigma", "allowed: >= 0"]),
    "zero_mass": (GOOD.replace("mass 1", "mass 0"), ["mass", "allowed: > 0"]),
    "zero_response": (GOOD.replace("response 1", "response 0"), ["response", "allowed: > 0"]),
    "negative_modulus": (GOOD.replace("modulus 100", "modulus -5"), ["modulus", "allowed: > 0"]),
    "negative_etad": (GOOD + " etad -1", ["etad", "allowed: >= 0"]),
    "missing_response": (GOOD.replace(" response 1", ""), ["needs sigma, kd, vd, mass, response and modulus"]),
    "unknown_keyword": (GOOD + " colour red", ["unknown keyword 'colour'", "allowed"]),
    "bad_number": (GOOD.replace("vd 0.1", "vd fast"), ["vd 'fast' is not a number"]),
    "bad_heat_loss": (GOOD + " heat_loss maybe", ["heat_loss 'maybe'", "allowed: yes, no"]),
    "negative_ks": (GOOD + " ks -1", ["ks", "allowed: >= 0"]),
    "bad_heat_loss_from": (GOOD + " heat_loss_from walls", [STYLE, "heat_loss_from 'walls'", "allowed: faces, layer"]),
    "heat_loss_without_heat_fix": (GOOD + " heat_loss yes", ["heat_loss yes needs fix melt/layer"]),
}


def deck(args, box="prism 0 ${L} 0 ${L} 0 ${L} 0 0 0", group="all", extra=""):
    text = DECK.replace("region          box prism 0 ${L} 0 ${L} 0 ${L} 0 0 0 units box",
                        f"region          box {box} units box")
    text = text.replace('else "fix drive all shear/periodic/spring ${drive_args}"',
                        f'else "{extra}fix drive {group} shear/periodic/spring {args}"')
    return text


VARS = dict(n=4, spring=1, nsteps=10, thermo_every=10)
ORTHOGONAL = [STYLE, "needs a triclinic box periodic in x, y and z"]
GROUP = [STYLE, "group 'few'", "allowed: all"]
DEFORM = [STYLE, "fix deform 'other' changes the box too"]


def catalogue():
    """The cases for docs/errors.md (tests/decks/errors_catalogue.py)."""
    good = deck(GOOD)
    for name in sorted(CASES):
        args, expected = CASES[name]
        yield dict(command=STYLE, case=name, deck=deck(args), good=good, expected=expected, variables=VARS,
                   setup=None)
    others = {"orthogonal_box": (deck(GOOD, box="block 0 ${L} 0 ${L} 0 ${L}"), ORTHOGONAL),
              "group_not_all": (deck(GOOD, group="few", extra='group few id 1:10" "'), GROUP),
              "with_fix_deform": (deck(GOOD, extra='fix other all deform 1 xy erate 0.1" "'), DEFORM)}
    for name, (text, expected) in others.items():
        yield dict(command=STYLE, case=name, deck=text, good=good, expected=expected, variables=VARS, setup=None)


@pytest.mark.parametrize("nranks", [1, 2])
@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_keyword(name, nranks):
    args, expected = CASES[name]
    expect_error(f"periodic_bad_input/{name}.{nranks}", deck(args), expected, VARS, nranks=nranks)


@pytest.mark.parametrize("nranks", [1, 2])
def test_orthogonal_box_refused(nranks):
    expect_error(f"periodic_bad_input/orthogonal.{nranks}", deck(GOOD, box="block 0 ${L} 0 ${L} 0 ${L}"),
                 ORTHOGONAL, VARS, nranks=nranks)


def test_group_other_than_all_refused():
    expect_error("periodic_bad_input/group", deck(GOOD, group="few", extra='group few id 1:10" "'), GROUP, VARS)


def test_with_fix_deform_refused():
    expect_error("periodic_bad_input/deform", deck(GOOD, extra='fix other all deform 1 xy erate 0.1" "'),
                 DEFORM, VARS)


def test_good_deck_runs():
    text = deck(GOOD).replace("${spring}", "1").replace("${nsteps}", "10").replace("${thermo_every}", "10")
    expect_good_deck_runs("periodic_bad_input/good", text.replace("variable n index 8", "variable n index 4"), 10)
