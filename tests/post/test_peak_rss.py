"""bench/peak_rss.py, the benchmark suite's memory column: the peak resident memory of the
command it runs, per MPI rank.  Oracle: children that touch a known number of bytes."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from meltable_post.base.launch import REPO

PEAK_RSS = REPO / "bench" / "peak_rss.py"
sys.path.insert(0, str(PEAK_RSS.parent))
from peak_rss import RANK_VARIABLES  # noqa: E402
MIB = 1024  # KiB


def run(tmp_path, child_code, env_extra=None):
    env = {k: v for k, v in os.environ.items() if k not in RANK_VARIABLES}
    env.update(env_extra or {})
    out = tmp_path / "peak"
    proc = subprocess.run([sys.executable, str(PEAK_RSS), str(out), sys.executable, "-c", child_code],
                          env=env, capture_output=True, text=True, timeout=120)
    return proc, out


TOUCH = "import sys; b = bytearray({n} * 1024 * 1024); b[::4096] = b'x' * len(b[::4096]); sys.exit({rc})"


@pytest.mark.parametrize("mib", [40, 200])
def test_peak_of_a_child_that_touches_known_memory(tmp_path, mib):
    proc, out = run(tmp_path, TOUCH.format(n=mib, rc=0))
    assert proc.returncode == 0, proc.stderr
    peak_kib = int(Path(f"{out}.0").read_text())
    # the bytes it touched, plus the interpreter itself (a few MB to a few tens of MB)
    assert mib * MIB <= peak_kib < (mib + 60) * MIB


def test_small_child_is_not_reported_as_large(tmp_path):
    proc, out = run(tmp_path, "pass")
    assert proc.returncode == 0
    assert int(Path(f"{out}.0").read_text()) < 60 * MIB


def test_rank_from_the_launcher_and_exit_status_passed_on(tmp_path):
    proc, out = run(tmp_path, TOUCH.format(n=1, rc=7), {"OMPI_COMM_WORLD_RANK": "3"})
    assert proc.returncode == 7
    assert Path(f"{out}.3").exists() and not Path(f"{out}.0").exists()
    proc, out = run(tmp_path, "pass", {"SLURM_PROCID": "5"})
    assert Path(f"{out}.5").exists()


def test_usage_without_command(tmp_path):
    proc = subprocess.run([sys.executable, str(PEAK_RSS), str(tmp_path / "x")], capture_output=True, text=True)
    assert proc.returncode == 2 and "usage" in proc.stderr
