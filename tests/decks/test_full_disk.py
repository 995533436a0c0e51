"""A full disk or an unwritable folder stops a run with an error that names
the path (cmake/liggghts-fixes.cmake, fixes 4 and 5).  /dev/full stands in for a full
disk: it opens, takes writes into the stream's buffer and refuses to store
them (ENOSPC), as a disk does that fills while a restart file is written.
Without the fix LIGGGHTS 3.8.0 closes the file unchecked and runs on.  An
error of one rank (these two) reaches the log only with fix 5."""
from pathlib import Path

import pytest

from lmprun import TWO_GRAINS, expect_error, first_error

FULL = Path("/dev/full")
DECK = TWO_GRAINS.format(newton="newton off") + """
write_restart {restart}
print "after write_restart"
"""


@pytest.mark.skipif(not FULL.exists(), reason="no /dev/full on this machine")
@pytest.mark.parametrize("nranks", [1, 2])
def test_restart_on_a_full_disk_stops_the_run_and_names_the_file(nranks):
    def full_disk(wd):
        (wd / "cell.restart.100").symlink_to(FULL)
    expect_error(f"full_disk.{nranks}", DECK.format(restart="cell.restart.100"),
                 ["Cannot write restart file cell.restart.100", "disk is full"], nranks=nranks, setup=full_disk)


@pytest.mark.parametrize("nranks", [1, 2])
def test_restart_into_a_folder_that_cannot_exist_names_the_file(nranks):
    # write_restart makes missing folders; one whose parent is a file cannot be made
    expect_error(f"unwritable.{nranks}", DECK.format(restart="a_file/cell.restart.100"),
                 ["Cannot open restart file a_file/cell.restart.100"], nranks=nranks,
                 setup=lambda wd: (wd / "a_file").write_text(""))


def test_the_same_deck_writes_its_restart_on_a_disk_with_room():
    seen = []
    proc, error, text = first_error("disk_with_room", DECK.format(restart="cell.restart.100"), setup=seen.append)
    assert proc.returncode == 0 and error is None and "after write_restart" in text
    assert (seen[0] / "cell.restart.100").stat().st_size > 0
