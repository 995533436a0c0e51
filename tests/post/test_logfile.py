"""meltable_post.readers.logfile on constructed logs laid out as LIGGGHTS 3.8 writes
them: two thermo quantities whose names LIGGGHTS cuts to the same 8
characters keep both columns (WORD, WORD#2), a log cut off mid-run ends at
its last complete row, several runs give several blocks, and join_blocks
lets a continuation replace the rows from its first step on."""
import numpy as np

from meltable_post.readers.logfile import column_keys, join_blocks, read_thermo

LOG = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)
thermo_style custom step time v_theta_hat v_theta_hatmax f_wall[6]
Step Time theta_ha theta_ha wall[6]
0 0 0.125 0.5 0.25
10 0.1 0.375 0.75 0.5
Loop time of 0.5 on 1 procs for 10 steps with 4 atoms

WARNING: something (domain.cpp:100)
Step Time theta_ha theta_ha wall[6]
10 0.1 0.375 0.75 0.5
20 0.2 0.625 1.25 1.5
30 0.3 0.875 1.5
"""


def test_repeated_header_words_keep_both_columns(tmp_path):
    path = tmp_path / "log.cell"
    path.write_text(LOG)
    first, second = read_thermo(str(path))
    assert list(first) == ["Step", "Time", "theta_ha", "theta_ha#2", "wall[6]"]
    assert first.header == ("Step", "Time", "theta_ha", "theta_ha", "wall[6]")
    np.testing.assert_array_equal(first["theta_ha"], [0.125, 0.375])      # v_theta_hat
    np.testing.assert_array_equal(first["theta_ha#2"], [0.5, 0.75])       # v_theta_hatmax


def test_cut_off_log_ends_at_the_last_complete_row(tmp_path):
    path = tmp_path / "log.cell"
    path.write_text(LOG)
    blocks = read_thermo(str(path))
    assert len(blocks) == 2
    np.testing.assert_array_equal(blocks[1]["Step"], [10, 20])             # the row cut at step 30 is dropped
    np.testing.assert_array_equal(blocks[1]["wall[6]"], [0.5, 1.5])


def test_column_keys_three_repeats():
    assert column_keys(["Step", "a", "b", "a", "a"]) == ["Step", "a", "b", "a#2", "a#3"]


def test_join_blocks_continuation_replaces_the_overlap(tmp_path):
    (tmp_path / "a").write_text("Step Time x\n0 0 1\n10 1 2\n20 2 3\n30 3 4\n")      # killed after step 30
    (tmp_path / "b").write_text("Step Time x\n20 2 30\n30 3 40\n40 4 50\nLoop time of 1\n")
    blocks = read_thermo(str(tmp_path / "a")) + read_thermo(str(tmp_path / "b"))
    s = join_blocks(blocks)
    np.testing.assert_array_equal(s["Step"], [0, 10, 20, 30, 40])
    np.testing.assert_array_equal(s["x"], [1, 2, 30, 40, 50])
