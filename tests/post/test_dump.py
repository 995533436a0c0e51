"""meltable_post.readers.dump reads dump custom and dump local text (plain and
gzipped) by the column names of the ITEM header, on constructed files laid
out as LIGGGHTS 3.8 writes them (dump_custom.cpp / dump_local.cpp
header_item): an optional LABEL item, triclinic bounds, an empty dump local
snapshot."""
import gzip

import numpy as np
import pytest

from meltable_post.readers.dump import parse_dump, read_dump, read_last, read_steps

CUSTOM = """ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp ff pp
0 10
-0.5 9.5
0 5
ITEM: ATOMS id type x f_Temp
2 1 0.25 1.5
1 1 0.125 0.75
3 2 -3e-17 2
ITEM: TIMESTEP
100
ITEM: LABEL
a label
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS xy xz yz pp ff pp
0 10 0.5
-0.5 9.5 0
0 5 0
ITEM: ATOMS id type x f_Temp
1 1 0.1000000000000000055511151231257827 0.8
2 1 0.2 1.25
3 2 0.3 2
"""

LOCAL = """ITEM: TIMESTEP
7
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS ff ff ff
-1.5 1.5
-1.5 1.5
-1.5 1.5
ITEM: ENTRIES c_contacts[1] c_contacts[2] c_contacts[13] 
1 2 0.01
2 3 0
ITEM: TIMESTEP
8
ITEM: NUMBER OF ENTRIES
0
ITEM: BOX BOUNDS ff ff ff
-1.5 1.5
-1.5 1.5
-1.5 1.5
ITEM: ENTRIES c_contacts[1] c_contacts[2] c_contacts[13] 
"""


def test_custom_by_name():
    a, b = parse_dump(CUSTOM)
    assert (a.step, b.step, len(a), a.kind) == (0, 100, 3, "ATOMS")
    assert a.columns == ("id", "type", "x", "f_Temp")
    np.testing.assert_array_equal(a["id"], [2, 1, 3])
    np.testing.assert_array_equal(a["f_Temp"], [1.5, 0.75, 2.0])
    assert a["x"][2] == -3e-17
    assert b["x"][0] == 0.1                         # full precision, correctly rounded
    np.testing.assert_array_equal(a.cols("x", "id"), [[0.25, 2], [0.125, 1], [-3e-17, 3]])
    np.testing.assert_array_equal(a.box, [[0, 10], [-0.5, 9.5], [0, 5]])
    assert b.box.shape == (3, 3) and b.box[0, 2] == 0.5
    # the boundary flags, orthogonal and triclinic (pp periodic, ff fixed)
    assert a.periodic == (True, False, True) and b.periodic == (True, False, True)
    s = a.sorted_by("id")
    assert s.periodic == a.periodic
    np.testing.assert_array_equal(s["f_Temp"], [0.75, 1.5, 2.0])
    assert "f_Temp" in a and "vx" not in a
    with pytest.raises(KeyError, match="no column 'vx'"):
        a["vx"]


def test_local_by_name_with_an_empty_snapshot():
    a, b = parse_dump(LOCAL)
    assert a.periodic == (False, False, False)
    assert a.kind == "ENTRIES" and a.columns == ("c_contacts[1]", "c_contacts[2]", "c_contacts[13]")
    np.testing.assert_array_equal(a["c_contacts[13]"], [0.01, 0.0])
    assert len(b) == 0 and b.data.shape == (0, 3) and b["c_contacts[1]"].shape == (0,)


def test_files_plain_and_gzipped(tmp_path):
    plain, packed = tmp_path / "state", tmp_path / "state.gz"
    plain.write_text(CUSTOM)
    with gzip.open(packed, "wt") as fh:
        fh.write(CUSTOM)
    for path in (plain, packed):
        snaps = read_dump(path)
        assert [s.step for s in snaps] == [0, 100]
        assert sorted(read_steps(path)) == [0, 100]
        np.testing.assert_array_equal(read_last(path)["f_Temp"], [0.8, 1.25, 2.0])


@pytest.mark.parametrize("text, message", [
    (CUSTOM.replace("3 2 0.3 2\n", ""), "2 of 3 rows"),
    (CUSTOM.replace("3 2 -3e-17 2", "3 2 -3e-17"), "11 values for 3 rows of 4 columns"),
    ("garbage\n", "expected 'ITEM: TIMESTEP'"),
])
def test_bad_text_is_an_error(text, message):
    with pytest.raises(ValueError, match=message):
        parse_dump(text)
