"""Result files are whole or absent (meltable_post.base.atomic): a full disk
(/dev/full, which refuses every write with ENOSPC) or an unwritable folder
stops the writer with an error that names the file, and nothing half-written
is left where a finished file is looked for."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from meltable_post.base import atomic
from meltable_post.analysis.regime import write_outputs

POST = Path(__file__).resolve().parents[2] / "post"
FULL = Path("/dev/full")
needs_full = pytest.mark.skipif(not FULL.exists(), reason="no /dev/full on this machine")


def full_disk_for(target: Path, tmp_name: str | None = None) -> None:
    """Make the temporary file of `target` a link to /dev/full."""
    (target.parent / (tmp_name or target.name + ".tmp")).symlink_to(FULL)


@needs_full
def test_full_disk_names_the_file_and_keeps_the_old_one(tmp_path):
    target = tmp_path / "summary.json"
    target.write_text("old\n")
    full_disk_for(target)
    with pytest.raises(OSError) as err:
        atomic.write_text(target, "x" * 100_000)
    assert str(err.value) == f"cannot write {target}: No space left on device"
    assert target.read_text() == "old\n"
    assert not (tmp_path / "summary.json.tmp").exists() and not (tmp_path / "summary.json.tmp").is_symlink()


def test_missing_folder_names_the_file(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    target = blocker / "table.csv"                 # a folder that cannot exist
    with pytest.raises(OSError) as err:
        atomic.write_text(target, "a,b\n")
    assert str(err.value).startswith(f"cannot write {target}: ")


def test_an_error_inside_the_block_leaves_the_target_alone(tmp_path):
    target = tmp_path / "t.csv"
    target.write_text("before\n")
    with pytest.raises(ZeroDivisionError):
        with atomic.replacing(target) as tmp:
            tmp.write_text("half")
            1 / 0
    assert target.read_text() == "before\n" and not tmp.exists()


@needs_full
def test_regime_outputs_on_a_full_disk_leave_no_summary(tmp_path):
    result = {"events": [], "summary": {"regime": "non_melting"}}
    full_disk_for(tmp_path / "summary.json")
    with pytest.raises(OSError, match=f"cannot write {tmp_path / 'summary.json'}: No space left on device"):
        write_outputs(result, tmp_path)
    assert not (tmp_path / "summary.json").exists()
    assert (tmp_path / "events.csv").read_text().startswith("event,")     # written whole before


@needs_full
def test_sweep_collect_on_a_full_disk_stops_with_one_line(tmp_path):
    point = tmp_path / "sw" / "G1_M0.5_r0.1"
    point.mkdir(parents=True)
    (point / "summary.json").write_text(json.dumps({"G": 1.0, "M": 0.5, "h_over_delta": 0.1, "status": "ok",
                                                    "regime": "cyclic", "predicted_regime": "cyclic"}))
    full_disk_for(tmp_path / "sw" / "points.csv")
    p = subprocess.run([sys.executable, "-m", "meltable_post.cli", "sweep", "collect", str(tmp_path / "sw")],
                       capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(POST)), timeout=120)
    assert p.returncode != 0
    assert f"cannot write {tmp_path / 'sw' / 'points.csv'}: No space left on device" in p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "sw" / "points.csv").exists()
