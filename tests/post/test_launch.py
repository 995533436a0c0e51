"""meltable_post.base.launch: the executable as a run in its own work folder
sees it (every driver starts LIGGGHTS there, so a relative path must be made
absolute first, and a bare name is left to PATH)."""
import os
from pathlib import Path

from meltable_post.base.launch import default_lmp, executable_path


def test_a_relative_path_is_made_absolute_and_a_bare_name_left_to_path(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert executable_path("build/lmp_meltable") == str(tmp_path / "build" / "lmp_meltable")
    assert executable_path("./lmp") == str(tmp_path / "lmp")
    assert executable_path("/opt/x/lmp") == "/opt/x/lmp"
    assert executable_path("lmp_meltable") == "lmp_meltable"


def test_a_relative_meltable_lmp_is_made_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MELTABLE_LMP", "bin/lmp")
    assert default_lmp() == str(tmp_path / "bin" / "lmp")
    assert Path(default_lmp()).is_absolute() and os.sep in default_lmp()
