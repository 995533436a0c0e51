"""Deck-test helpers on top of meltable_post.drivers.run (the run driver): a fresh
work folder per test, and the check of a deck that must fail."""
from __future__ import annotations

import os
import shutil
import signal
import time
from pathlib import Path

from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck


# The start of the bad-input decks: two touching unit grains in a bounded
# box; {newton} is a format field (the deck's newton line).
TWO_GRAINS = """
units lj
atom_style granular
atom_modify map array
boundary f f f
{newton}
communicate single vel yes
region box block -2 2 -2 2 -2 2 units box
create_box 1 box
create_atoms 1 single -0.45 0 0 units box
create_atoms 1 single 0.45 0 0 units box
set group all density 1.0 diameter 1.0
"""


def workdir(name: str) -> Path:
    """An empty folder MELTABLE_WORKDIR/name (default build/tests/deck-runs/name)."""
    base = Path(os.environ.get("MELTABLE_WORKDIR") or (REPO / "build" / "tests" / "deck-runs"))
    d = base / name
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d


def first_error(name: str, deck_text: str, variables: dict | None = None, nranks: int = 1, setup=None):
    """Run a deck that must fail in MELTABLE_WORKDIR/name; return (completed
    process, its first LIGGGHTS ERROR line or None, log + screen text).
    `setup(wd)` may write input files first."""
    wd = workdir(name)
    if setup:
        setup(wd)
    deck = wd / "in.deck"
    deck.write_text(deck_text)
    _, text, proc = run_deck(deck, nranks, wd, variables, timeout=120, check=False)
    errors = [l for l in text.splitlines() if "ERROR" in l]
    return proc, (errors[0] if errors else None), text


def expect_error(name: str, deck_text: str, expected: list, variables: dict | None = None,
                 nranks: int = 1, setup=None):
    """Run a deck that must fail: a non-zero exit and a LIGGGHTS ERROR line
    containing every word of `expected` (the first ERROR line)."""
    proc, error, text = first_error(name, deck_text, variables, nranks, setup)
    assert proc.returncode != 0, f"{name}: deck ran to the end"
    assert error, f"{name}: no ERROR line (crash?):\n{text[-2000:]}\n{proc.stderr[-2000:]}"
    for word in expected:
        assert word in error, f"{name}: '{word}' not in {error!r}"


def expect_warning(name: str, deck_text: str, expected: list, nsteps: int):
    """Run a deck that must work but warn: exit 0, the last thermo row at step
    `nsteps`, and a LIGGGHTS WARNING line containing every word of `expected`."""
    wd = workdir(name)
    deck = wd / "in.deck"
    deck.write_text(deck_text)
    blocks, text, proc = run_deck(deck, 1, wd, timeout=120, check=False)
    assert proc.returncode == 0 and blocks[-1]["Step"][-1] == nsteps, text[-2000:]
    warnings = [l for l in text.splitlines() if "WARNING" in l and all(w in l for w in expected)]
    assert warnings, f"{name}: no WARNING with {expected}:\n{text[-3000:]}"


def expect_good_deck_runs(name: str, deck_text: str, nsteps: int):
    """Run a deck that must work (the control of a bad-input test): exit 0,
    the last thermo row at step `nsteps`."""
    wd = workdir(name)
    deck = wd / "in.deck"
    deck.write_text(deck_text)
    blocks, _, proc = run_deck(deck, 1, wd, timeout=120)
    assert proc.returncode == 0 and blocks[-1]["Step"][-1] == nsteps


def table_catalogue(command: str, base: str, good: dict, cases: dict):
    """docs/errors.md entries (tests/decks/errors_catalogue.py) of a bad-input table whose
    cases are format changes of one deck template: {name: (changes, expected fragments)}."""
    good_deck = base.format(**good)
    for name in sorted(cases):
        changes, expected = cases[name]
        yield dict(command=command, case=name, deck=base.format(**dict(good, **changes)), good=good_deck,
                   expected=expected, variables=None, setup=None)


def session_processes(sid):
    """PIDs of the live processes of session `sid` (from /proc: Open MPI's launcher puts each rank
    in a process group of its own, so killing the launcher's group left the rank running, and it
    could write the next restart file before the resumed run chose the newest)."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":   # after "pid (comm)": state ppid pgrp session ...
            pids.append(int(stat.parent.name))
    return pids


def kill_session(sid, timeout=30.0):
    """SIGKILL every process of session `sid` and wait until none is left."""
    deadline = time.time() + timeout
    while True:
        left = session_processes(sid)
        if not left:
            return
        assert time.time() < deadline, f"processes {left} of the killed run survive"
        for pid in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.05)
