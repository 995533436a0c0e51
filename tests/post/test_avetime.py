"""meltable_post.readers.avetime: a fix ave/time file by the names of its header."""
import numpy as np
import pytest

from meltable_post.readers.avetime import read_ave_time


def test_columns_by_name(tmp_path):
    path = tmp_path / "levels.dat"
    path.write_text("# Time-averaged data for fix avg\n# TimeStep v_sig c_ke_gouge\n"
                    "15000 1 0.000303698\n30000 1.02 1.5e-4\n")
    d = read_ave_time(path)
    assert list(d) == ["TimeStep", "v_sig", "c_ke_gouge"]
    np.testing.assert_array_equal(d["TimeStep"], [15000, 30000])
    np.testing.assert_array_equal(d["v_sig"], [1.0, 1.02])


def test_refuses_other_files(tmp_path):
    vector = tmp_path / "vector.dat"
    vector.write_text("# Time-averaged data for fix avg\n# TimeStep Number-of-rows\n# Row c_x\n100 2\n1 0.5\n")
    with pytest.raises(ValueError, match="mode vector"):
        read_ave_time(vector)
    short = tmp_path / "short.dat"
    short.write_text("# TimeStep v_sig v_gap\n100 1 2\n200 1\n")
    with pytest.raises(ValueError, match="line 3 has 2 values, the header 3 names"):
        read_ave_time(short)
    bare = tmp_path / "bare.dat"
    bare.write_text("1 2\n")
    with pytest.raises(ValueError, match="line 1 before the '# TimeStep"):
        read_ave_time(bare)
