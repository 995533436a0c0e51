"""The Python table of fix outputs (meltable_post.readers.outputs) is the C++ one:
for each fix style, the names and 1-based indices equal those of its
`enum Output` in the header, read here from the header's text (OUT_X -> x,
enum value v -> f_ID[v + 1]).  Adding, removing or reordering an enum value
without updating the table fails this test."""
import re

import pytest

from meltable_post.base.launch import REPO
from meltable_post.readers import outputs
from meltable_post.readers.outputs import CLUSTER_BOND, CLUSTER_HISTOGRAM_BINS, FIX_STYLES, MELT_LAYER, WALL_SHEAR_SPRING



def parse_output_enum(text):
    """{OUT_NAME: value} of the `enum Output { ... };` in C++ source text
    (comments removed; values implicit or integer literals); OUT_COUNT
    included."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    m = re.search(r"\benum\s+Output\s*\{(.*?)\}\s*;", text, flags=re.S)
    assert m, "no `enum Output { ... };`"
    values, nxt = {}, 0
    for item in (w.strip() for w in m.group(1).split(",")):
        if not item:
            continue
        name, _, value = (p.strip() for p in item.partition("="))
        assert re.fullmatch(r"OUT_\w+", name), f"enumerator {name!r} does not start with OUT_"
        if value:
            assert re.fullmatch(r"\d+", value), f"{name} = {value!r}: only integer literals are parsed"
            nxt = int(value)
        values[name] = nxt
        nxt += 1
    return values


def enum_table(path):
    """[(python name, 1-based index)] of a header's enum Output, OUT_COUNT checked and left out."""
    values = parse_output_enum(path.read_text())
    count = values.pop("OUT_COUNT", None)
    assert count == len(values), f"{path.name}: OUT_COUNT = {count}, {len(values)} outputs"
    return sorted(((n[len("OUT_"):].lower(), v + 1) for n, v in values.items()), key=lambda p: p[1])


@pytest.mark.parametrize("style", FIX_STYLES, ids=lambda s: s.style)
def test_table_matches_cpp_enum(style):
    expected = enum_table(REPO / style.header)
    assert [i for _, i in expected] == list(range(1, len(expected) + 1)), "enum values not 0, 1, 2, ..."
    got = [(n, style.index(n)) for n in style.names]
    assert got == expected


def test_parser_reads_values_and_comments():
    text = "struct A { enum Other { X }; enum Output { OUT_A = 0, /* c, d */ OUT_B,\n // e, f\n OUT_C = 5, OUT_COUNT }; };"
    assert parse_output_enum(text) == {"OUT_A": 0, "OUT_B": 1, "OUT_C": 5, "OUT_COUNT": 6}


def test_names_unique_across_styles():
    names = [n for s in FIX_STYLES for n in s.names]
    assert len(names) == len(set(names))


def test_lookups():
    block = {"heat[3]": [0.5], "wall[6]": [0.3]}
    assert outputs.column(block, "heat", "melt_fraction") == [0.5]
    assert outputs.column(block, "wall", "tau_over_sigma") == [0.3]
    assert MELT_LAYER.of("heat")("bonds_broken_shear") == "heat[15]"
    assert WALL_SHEAR_SPRING.of("wall").ref("dashpot_heat") == "f_wall[14]"
    assert WALL_SHEAR_SPRING.of("w").refs("driver_x", "wall_x") == "f_w[1] f_w[2]"
    with pytest.raises(KeyError, match="allowed"):
        MELT_LAYER.index("tau")
    with pytest.raises(KeyError, match="no fix output 'colour' .allowed: mean_temp, "):
        outputs.key("heat", "colour")


def test_cluster_bond_table_matches_cpp_enum():
    """compute cluster/bond: OUT_CLUSTERS, OUT_LARGEST, OUT_IN_CLUSTERS, OUT_HIST0, then
    OUT_COUNT = OUT_HIST0 + NBINS (the histogram's bins follow OUT_HIST0)."""
    text = (REPO / CLUSTER_BOND.header).read_text()
    nbins = int(re.search(r"static const int NBINS = (\d+);", text).group(1))
    assert nbins == CLUSTER_HISTOGRAM_BINS
    assert re.search(r"OUT_COUNT\s*=\s*OUT_HIST0\s*\+\s*NBINS", text)
    values = parse_output_enum(re.sub(r"OUT_COUNT\s*=\s*OUT_HIST0\s*\+\s*NBINS", "OUT_COUNT", text))
    assert values == {"OUT_CLUSTERS": 0, "OUT_LARGEST": 1, "OUT_IN_CLUSTERS": 2, "OUT_HIST0": 3, "OUT_COUNT": 4}
    assert [CLUSTER_BOND.index(n) for n in ("clusters", "largest", "in_clusters", "hist0")] == [1, 2, 3, 4]
    assert len(CLUSTER_BOND.names) == 3 + nbins
    assert CLUSTER_BOND.of("cl").ref("largest") == "c_cl[2]" and CLUSTER_BOND.of("cl")("hist2") == "cl[6]"
