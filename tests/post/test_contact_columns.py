"""meltable_post.readers.contacts: the history slot names are those of
src_meltable/meltable_history.h (name for name, in slot order), the column
layout of compute pair/gran/local follows its keywords, and a dump local is
read by meaning."""
import re

import numpy as np
import pytest

from meltable_post.base.launch import REPO
from meltable_post.readers import contacts
from meltable_post.readers.contacts import HISTORY, HISTORY_TANGENTIAL, columns, deck_keywords, read_contacts, read_last_contacts



def test_history_is_the_cpp_table():
    text = (REPO / "src_meltable" / "meltable_history.h").read_text()
    table = text[text.index("#define MELTABLE_HISTORY_TABLE"):text.index("enum Slot")]
    names = re.findall(r"X\(\s*\w+\s*,\s*\"(\w+)\"", table)
    assert tuple(names) == HISTORY
    # the history without contact_output: the slots of kContactStored, by their enum names
    ids = re.findall(r"X\(\s*(\w+)\s*,", table)
    stored = re.search(r"kContactStored\[CONTACT_STORED\]\s*=\s*\{([^}]*)\}", text).group(1)
    assert tuple(names[ids.index(w.strip())] for w in stored.split(",")) == HISTORY_TANGENTIAL


def test_layout_follows_the_keywords():
    c = columns("id force_normal force_tangential history")
    assert [c[n] for n in ("id_i", "id_j", "periodic")] == ["c_contacts[1]", "c_contacts[2]", "c_contacts[3]"]
    assert c["force_normalx"] == "c_contacts[4]" and c["force_tangentialz"] == "c_contacts[9]"
    assert c["shearx"] == "c_contacts[10]" and c["delta_b"] == "c_contacts[13]"
    assert c["bond_failure_index"] == "c_contacts[26]" and c["bond_energy"] == "c_contacts[27]"
    # the compute's order, not the deck's: history after the ids
    assert columns("history id", "pairs")["delta_b"] == "c_pairs[7]"
    after = columns("id history heatFlux contactArea", history=("shearx", "sheary", "shearz"))
    assert after["contact_area"] == "c_contacts[7]" and after["heat_flux"] == "c_contacts[8]"
    with pytest.raises(ValueError, match="unknown keyword"):
        columns("id colour")


def test_decks_comments_agree():
    # the layouts the decks' comments spell out
    stock = columns(deck_keywords(REPO / "examples" / "stock_shear" / "in.common"))
    assert stock["shearx"] == "c_contacts[10]"
    assert columns(deck_keywords(REPO / "tests" / "decks" / "in.pairs"))["shearx"] == "c_contacts[4]"


def test_deck_keywords(tmp_path):
    deck = tmp_path / "in.deck"
    deck.write_text("compute ke all ke\ncompute contacts all pair/gran/local id &\n  history # comment\n")
    assert deck_keywords(deck) == "id history"
    with pytest.raises(ValueError, match="no 'compute other"):
        deck_keywords(deck, "other")


def test_read_by_meaning(tmp_path):
    path = tmp_path / "contacts"
    rows = [[3, 1, 0.5, 0.01], [1, 2, -0.25, 0.0], [1, 1, 0.0, 0.02]]
    body = "\n".join(" ".join(str(v) for v in r) for r in rows)
    path.write_text("ITEM: TIMESTEP\n7\nITEM: NUMBER OF ENTRIES\n3\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                    "ITEM: ENTRIES c_contacts[1] c_contacts[2] c_contacts[4] c_contacts[13]\n" + body + "\n")
    kw = "id force_normal force_tangential history"
    (c,) = read_contacts(path, kw)
    assert c.step == 7 and len(c) == 3
    np.testing.assert_array_equal(c["delta_b"], [0.01, 0.0, 0.02])
    np.testing.assert_array_equal(c.cols("id_i", "force_normalx"), [[3, 0.5], [1, -0.25], [1, 0.0]])
    s = c.sorted_by_pair()
    np.testing.assert_array_equal(s.cols("id_i", "id_j"), [[1, 1], [1, 2], [3, 1]])
    assert "delta_b" in c and "delta_s" not in c
    with pytest.raises(KeyError, match="c_contacts\\[15\\]"):
        c["delta_s"]                                   # the dump left it out
    with pytest.raises(KeyError, match="no column 'colour'"):
        c["colour"]
    assert read_last_contacts(path, kw).step == 7
    assert contacts.read_contact_steps(path, kw)[7].step == 7


def _lattice(n, spacing, diameters):
    """A simple cubic lattice of n^3 sites, spacing `spacing`, in a box of n spacings per side."""
    g = (np.arange(n) + 0.5) * spacing
    x = np.array([(a, b, c) for a in g for b in g for c in g])
    return x, np.full(len(x), 0.5 * diameters), np.array([[0., n * spacing]] * 3)


def test_touching_pairs_of_a_lattice():
    n = 8   # 512 grains in two blocks of rows: the first one's window reaches round the periodic x
    # grains a little wider than the spacing touch their 6 face neighbours: 3 n^3 pairs periodic in
    # x, y and z, one layer of pairs fewer along a fixed y (n^2 (n - 1) there)
    x, r, box = _lattice(n, 1.0, 1.01)
    assert contacts.touching_pairs(x, r, box, periodic=(True, True, True)) == 3 * n ** 3
    assert contacts.touching_pairs(x, r, box, periodic=(True, False, True)) == 2 * n ** 3 + n ** 2 * (n - 1)
    # wider than the face diagonal: the 12 edge neighbours too (6 more pairs per site), not the
    # 8 corners (sqrt(3) > 1.5)
    x, r, box = _lattice(n, 1.0, 1.5)
    assert contacts.touching_pairs(x, r, box, periodic=(True, True, True)) == 9 * n ** 3
    # exactly the spacing: r^2 = (R_i + R_j)^2 is not touching
    x, r, box = _lattice(n, 1.0, 1.0)
    assert contacts.touching_pairs(x, r, box, periodic=(True, True, True)) == 0
    # the mask: pairs of two uncounted grains are left out (the y = 0.5 layer: its own pairs)
    x, r, box = _lattice(n, 1.0, 1.01)
    counted = x[:, 1] > 1.
    within_walls = 2 * n ** 3 + n ** 2 * (n - 1) - 2 * n ** 2
    assert contacts.touching_pairs(x, r, box, periodic=(True, False, True), counted=counted) == within_walls


def test_touching_pairs_across_the_periodic_boundary():
    # two grains at the two ends of a periodic x: touching through the boundary only
    x = np.array([[0.1, 1., 1.], [9.5, 1., 1.]])
    r = np.array([0.5, 0.5])
    box = np.array([[0., 10.], [0., 2.], [0., 2.]])
    assert contacts.touching_pairs(x, r, box, periodic=(True, False, True)) == 1
    assert contacts.touching_pairs(x, r, box, periodic=(False, False, True)) == 0
    assert contacts.touching_pairs([], [], box, periodic=(True, False, True)) == 0
    with pytest.raises(ValueError, match="a flag per axis"):
        contacts.touching_pairs(x, r, box, periodic=())


def test_touching_pairs_against_every_pair():
    # a random loose packing, periodic in x and z: the count against the test of all N^2 pairs
    rng = np.random.default_rng(7)
    n = 1500
    box = np.array([[-3.7, 8.3], [-0.5, 9.], [2., 8.]])
    x = box[:, 0] + rng.random((n, 3)) * (box[:, 1] - box[:, 0])
    r = rng.uniform(0.4, 0.5, n)
    counted = rng.random(n) < 0.8
    length = box[:, 1] - box[:, 0]
    d = x[:, None, :] - x[None, :, :]
    for k in (0, 2):
        d[..., k] -= length[k] * np.round(d[..., k] / length[k])
    touch = (np.sum(d * d, axis=2) < (r[:, None] + r[None, :]) ** 2) & (counted[:, None] | counted[None, :])
    expected = int(np.count_nonzero(np.triu(touch, k=1)))
    assert expected > 1000
    assert contacts.touching_pairs(x, r, box, periodic=(True, False, True), counted=counted) == expected
