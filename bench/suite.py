#!/usr/bin/env python3
"""Benchmark suite (issue 13; docs/performance.md): every figure side by side in one invocation.

On one prepared packing per size (meltable_post.drivers.packing, compressed by examples/stock_shear/
in.prepare), with the same number of steps each, alternating the cases `--repeats` times:

  stock         examples/stock_shear/in.shear, `gran model hertz tangential history`
  melting off   the same deck with `gran model meltable` (no melt: the same forces)
  cell loading  examples/shear_cell/in.shear_cell with the helper's parameters (G = 1, M = 0.5,
                h/Delta = 0.1): pair + fix melt/layer + fix wall/shear/spring, before any melt
  cell slip     the same cell continued from a restart written while its first slip melts
                (its onset: the first restart, of those written every 10,000 steps, at or after
                the first thermo step with over 1 % melt; melt and bonds present; small size
                only: the run to the slip, 700,000 steps, is made once per --work folder)
  cell slip, peak melt   the same from the restart of that 700,000-step run with the most melt
                (the first slip's peak, or a later slip's)

each on the rank counts of --ranks (default 1 and 2).  With --heat-every N cell loading and the
two slip cases run also with fix melt/layer `every N` (the deck's heat_every: heat, melt and Eq. 5
every N steps; with the main executable only).  Prints, per case: the cost per atom-step of the
whole loop in ns (loop time x ranks / (atoms x steps), median), the ratio to stock of
the same size and rank count, the touching pairs per atom (meltable_post.readers.contacts.touching_pairs,
the mean of the run's first and last step, from its dump; of each rank count's first repeat) and
the ratio to stock per contact (the cost per contact-step over stock's: a case with more contacts
costs more per atom-step at the same price per contact), the speed-up over 1 rank (a
strong-scaling table with --ranks 1 2 4 8 ...), LIGGGHTS's memory estimate per rank (its
arrays), the peak resident memory of the largest rank (bench/peak_rss.py: the whole process,
executable and MPI included), and its Pair / Neigh / Comm / Outpt / Other split (Other: the
fixes).
With --baseline LMP the meltable cases run with that executable too (before/after of a change).
With --record FILE the table, with the date, machine, commit, the executable's version (its banner,
with the instruction set of its build) and command, also replaces the
block between `<!-- suite-record begin -->` and `<!-- suite-record end -->` in FILE (for
docs/performance.md).

    python bench/suite.py [--steps 10000] [--repeats 2] [--sizes small large 8k 30k] [--ranks 1 2]
                          [--lmp LMP] [--baseline OLD_LMP] [--no-slip] [--heat-every N]
                          [--work DIR] [--record FILE]

Sizes: small 604 grains (walls included), large 2,668, 8k 8,356, 30k 28,310 (default small large).
--lmp: the executable (default $MELTABLE_LMP, else build/lmp_meltable); --work: the packings and
the slip restarts, one folder per size, kept between runs (default /tmp/meltable-bench).
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from meltable_post.readers.contacts import touching_pairs  # noqa: E402
from meltable_post.readers.dump import read_steps  # noqa: E402
from meltable_post.readers.outputs import MELT_LAYER  # noqa: E402
from meltable_post.drivers.params import deck_variables, shear_cell_params  # noqa: E402
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck  # noqa: E402
from meltable_post.base.launch import REPO, lmp_executable  # noqa: E402
from meltable_post.readers.logfile import read_thermo  # noqa: E402

CELL = REPO / "examples" / "shear_cell" / "in.shear_cell"
PEAK_RSS = REPO / "bench" / "peak_rss.py"
# packings (meltable_post.drivers.packing.shear_cell): 604, 2,668, 8,356 and 28,310 grains (walls included)
SIZES = {"small": {"seed": 3}, "large": {"seed": 1, "nx": 20, "nz": 10, "layers": 14},
         "8k": {"seed": 1, "nx": 34, "nz": 17, "layers": 16}, "30k": {"seed": 1, "nx": 66, "nz": 33, "layers": 14}}
SLIP_SEARCH_STEPS, SLIP_RESTART_EVERY = 700_000, 10_000
SPLIT = ("Pair", "Neigh", "Comm", "Outpt", "Other")
GOUGE_TYPE = 1                    # the decks exclude the pairs of two wall grains (types 2, 3) from their lists
HEAT = MELT_LAYER.of("heat")      # fix melt/layer of the shear deck


def log_figures(text: str) -> dict:
    """Loop time, steps, atoms, memory per rank and the time split of the last run of a log."""
    loop, steps, atoms = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms",
                                    text)[-1]
    out = {"loop": float(loop), "steps": int(steps), "atoms": int(atoms),
           "memory_mb": float(re.findall(r"Memory usage per processor = ([\d.eE+-]+) Mbytes", text)[-1])}
    for name in SPLIT:
        out[name] = float(re.findall(rf"^{name}\s+time \(%\) = [\d.eE+-]+ \(([\d.eE+-]+)\)", text, re.M)[-1])
    return out


def run_measuring_peak_rss(deck: Path, nranks: int, wd: Path, variables: dict, exe: str) -> float:
    """Run one case (log.bench in wd) with each rank under bench/peak_rss.py; return the largest
    peak resident memory of its ranks, MB (the whole process: executable, MPI and all arrays)."""
    out = wd / "peak_rss"
    for old in wd.glob("peak_rss.*"):
        old.unlink()
    wrapper = wd / "peak_rss_lmp.sh"
    wrapper.write_text(f"#!/bin/sh\nexec {shlex.quote(sys.executable)} {shlex.quote(str(PEAK_RSS))} "
                       f"{shlex.quote(str(out))} {shlex.quote(exe)} \"$@\"\n")
    wrapper.chmod(0o755)
    run_deck(deck, nranks, wd, variables, log="log.bench", lmp=str(wrapper))
    peaks = [int(f.read_text()) for f in wd.glob("peak_rss.[0-9]*")]
    if len(peaks) != nranks:
        raise RuntimeError(f"peak_rss: {len(peaks)} of {nranks} ranks wrote their peak memory ({out}.RANK)")
    return max(peaks) / 1024.


def restart_step(restart_file: str) -> int:
    """The step of a restart file named PREFIX.restart.STEP (the shear deck's write_restart)."""
    return int(restart_file.rsplit(".", 1)[1])


def case_contacts(wd: Path, variables: dict, steps: int) -> float:
    """Touching pairs of a case, the mean of its run's first and last step, from the dump the run
    writes every `steps` steps (OUT.grains: the stock deck with dump_every, the shear cell with
    its dump_every; a resumed run appends to it, so the latest snapshot of a step counts).  Pairs
    of two wall grains are not counted (the decks' lists exclude them)."""
    first = restart_step(variables["restart_file"]) if variables.get("resume") else 0
    snaps = read_steps(wd / f"{variables['out']}.grains")
    counts = []
    for step in (first, first + steps):
        if step not in snaps:
            raise RuntimeError(f"{wd / variables['out']}.grains has no snapshot of step {step}")
        s = snaps[step]
        counts.append(touching_pairs(s.cols("x", "y", "z"), s["radius"], s.box, s.periodic,
                                     counted=s["type"] == GOUGE_TYPE))
    return sum(counts) / len(counts)


def cell_params(wd: Path, nsteps: int, thermo_every: int) -> str:
    p = shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6)
    (wd / "params.in").write_text(deck_variables(p, nsteps, thermo_every, nsteps))
    return "params.in"


def slip_restarts(wd: Path, nranks: int, lmp: str) -> dict:
    """Restart files of the small cell during its first melting slip, read off the run to it
    (log.slip: made once per work folder, by the executable of that first invocation):
    {"cell slip": the first restart at or after the first thermo step with more than 1 % melt
    (the slip's onset), "cell slip, peak melt": the restart of that run with the largest melt
    fraction}."""
    if not (wd / "log.slip").exists():
        params = cell_params(wd, SLIP_SEARCH_STEPS, 1000)
        run_deck(CELL, nranks, wd, {"data": "prepared.data", "params": params, "out": "slip",
                                    "restart_every": SLIP_RESTART_EVERY}, log="log.slip", lmp=lmp)
    rows = [(int(s), f) for b in read_thermo(str(wd / "log.slip")) for s, f in zip(b["Step"], b[HEAT("melt_fraction")])]
    melting = [s for s, f in rows if f > 0.01]
    if not melting:
        raise RuntimeError(f"no melting slip within {SLIP_SEARCH_STEPS} steps ({wd / 'log.slip'})")
    onset = int(-(-melting[0] // SLIP_RESTART_EVERY) * SLIP_RESTART_EVERY)
    peak = max((f, s) for s, f in rows if s % SLIP_RESTART_EVERY == 0 and (wd / f"slip.restart.{s}").exists())[1]
    return {"cell slip": f"slip.restart.{onset}", "cell slip, peak melt": f"slip.restart.{peak}"}


def cases(size: str, wd: Path, steps: int, lmp: str, baseline: str | None, common: dict, restarts: dict,
          heat_every: int | None = None):
    """(name, executable, deck, variables) of one size."""
    stock = dict(common, data="prepared.data", nshear=steps, thermo_every=steps, dump_every=steps, out="stock")
    out = [("stock", lmp, STOCK_SHEAR / "in.shear", dict(stock, model="hertz"))]
    builds = [("", lmp)] + ([(" (baseline)", baseline)] if baseline else [])
    params = cell_params(wd, steps, steps)
    for tag, exe in builds:
        out.append((f"melting off{tag}", exe, STOCK_SHEAR / "in.shear", dict(stock, model="meltable")))
        out.append((f"cell loading{tag}", exe, CELL, {"data": "prepared.data", "params": params, "out": "b",
                                                       "restart_every": 0}))
        for name, restart in restarts.items():
            out.append((f"{name}{tag}", exe, CELL, {"params": params, "out": "b", "restart_every": 0,
                                                     "resume": 1, "restart_file": restart,
                                                     "nsteps": steps + restart_step(restart)}))
    if heat_every:
        for name, exe, deck, variables in [c for c in out if c[0] == "cell loading" or c[0] in restarts]:
            out.append((f"{name}, heat every {heat_every}", exe, deck, dict(variables, heat_every=heat_every)))
    return out


RECORD_BEGIN, RECORD_END = "<!-- suite-record begin -->", "<!-- suite-record end -->"


def machine() -> str:
    """CPU model, cores and compiler-independent facts of this machine, one line."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}: {model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def commit() -> str:
    """The repository's commit (with '+changes' when the package's sources or build differ from it)."""
    def git(*args):
        return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True).stdout.strip()
    head = git("rev-parse", "--short", "HEAD") or "unknown"
    changed = git("status", "--porcelain", "--", "src_meltable", "CMakeLists.txt", "cmake")
    return head + ("+changes" if changed else "")


def banner(log_text: str) -> str:
    """The executable's version from a log's banner (with the build's instruction set:
    "LIGGGHTS-PUBLIC 3.8.0 + meltable 0.1.0, -march=native"), or "unknown"."""
    m = re.search(r"^LIGGGHTS \(Version (.+)\)\s*$", log_text, re.M)
    return m.group(1) if m else "unknown"


def record(path: Path, table: list[str], notes: list[str], version: str = "unknown") -> None:
    """Replace the suite-record block of `path` with the table and how it was made."""
    text = path.read_text()
    if RECORD_BEGIN not in text or RECORD_END not in text:
        raise SystemExit(f"--record: {path} has no '{RECORD_BEGIN}' ... '{RECORD_END}' block")
    cmd = "python3 bench/suite.py " + " ".join(shlex.quote(x) for x in sys.argv[1:])
    binding = os.environ.get("OMPI_MCA_hwloc_base_binding_policy", "none (meltable_post.drivers.run default)")
    block = [RECORD_BEGIN, "",
             f"Recorded by `bench/suite.py --record` on {datetime.date.today().isoformat()}, machine "
             f"{machine()}, commit {commit()}, executable {version}, Open MPI binding {binding}:", "",
             "```sh", cmd, "```", "", *table, "", *notes, *([""] if notes else []), RECORD_END]
    head, rest = text.split(RECORD_BEGIN, 1)
    tail = rest.split(RECORD_END, 1)[1]
    path.write_text(head + "\n".join(block) + tail)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--sizes", nargs="+", choices=sorted(SIZES), default=["small", "large"])
    ap.add_argument("--ranks", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--baseline", help="another lmp_meltable for the meltable cases (before/after)")
    ap.add_argument("--no-slip", action="store_true", help="skip the slip case (its preparation runs 700k steps)")
    ap.add_argument("--heat-every", type=int, default=None,
                    help="also run the cell cases with fix melt/layer every N (the deck's heat_every)")
    ap.add_argument("--work", default="/tmp/meltable-bench", help="packings and the slip restart, kept between runs")
    ap.add_argument("--lmp", default=None)
    ap.add_argument("--record", type=Path, help="also write the table into this file's suite-record block")
    a = ap.parse_args()
    if not a.no_slip and "small" in a.sizes and (a.steps <= 0 or SLIP_RESTART_EVERY % a.steps):
        raise SystemExit(f"bench/suite.py: --steps {a.steps} must divide {SLIP_RESTART_EVERY} with the slip cases "
                         "(their contacts are counted from the dumps of their first and last step, written every "
                         "--steps steps from step 0; or --no-slip)")
    lmp = a.lmp or lmp_executable()
    rows, notes, version, contacts = {}, [], "unknown", {}
    for size in a.sizes:
        wd = Path(a.work) / size
        wd.mkdir(parents=True, exist_ok=True)
        if not (wd / "geometry.json").exists():
            geo, _ = prepare_shear_cell(wd, lmp=lmp, nranks=max(a.ranks), **SIZES[size])
            (wd / "geometry.json").write_text(json.dumps({"area": geo["area"], "ntop": geo["n_wall"]}))
        common = dict(json.loads((wd / "geometry.json").read_text()), deckdir=STOCK_SHEAR)
        restarts = {} if (a.no_slip or size != "small") else slip_restarts(wd, max(a.ranks), lmp)
        if restarts:
            notes.append("Slip cases from " + ", ".join(f"`{r}` ({n})" for n, r in restarts.items())
                         + f" of {wd / 'log.slip'}.")
        for nranks in a.ranks:
            todo = cases(size, wd, a.steps, lmp, a.baseline, common, restarts, a.heat_every)
            for _ in range(a.repeats):
                for name, exe, deck, variables in todo:
                    peak = run_measuring_peak_rss(deck, nranks, wd, variables, exe)
                    text = (wd / "log.bench").read_text()
                    if exe == lmp and version == "unknown":
                        version = banner(text)
                    f = dict(log_figures(text), peak_rss_mb=peak)
                    if (size, nranks, name) not in contacts:
                        contacts[(size, nranks, name)] = case_contacts(wd, variables, a.steps)
                    rows.setdefault((size, nranks, name), []).append(f)
    print(f"# bench/suite.py: {a.steps} steps per case, median of {a.repeats}, {lmp} ({version})")
    table = ["| size | atoms | ranks | case | ns / atom-step | / stock | contacts / atom | / stock per contact | "
             "speed-up vs 1 rank | MB / rank | peak RSS MB / rank | "
             + " | ".join(f"{s} %" for s in SPLIT) + " |", "|---" * (11 + len(SPLIT)) + "|"]
    for (size, nranks, name), fs in rows.items():
        cost = statistics.median(f["loop"] * nranks / (f["atoms"] * f["steps"]) for f in fs)
        wall = {n: statistics.median(g["loop"] for g in rows[(size, n, name)]) for n in a.ranks
                if (size, n, name) in rows}
        stock = statistics.median(g["loop"] for g in rows[(size, nranks, "stock")])
        speedup = f"{wall[1] / wall[nranks]:.2f}" if nranks > 1 and 1 in wall else ""
        split = " | ".join(f"{statistics.median(f[s] for f in fs):.1f}" for s in SPLIT)
        to_stock = statistics.median(f["loop"] for f in fs) / stock
        n_contacts, n_stock = contacts[(size, nranks, name)], contacts[(size, nranks, "stock")]
        table.append(f"| {size} | {fs[0]['atoms']} | {nranks} | {name} | {cost * 1e9:.1f} | {to_stock:.3f} | "
                     f"{n_contacts / fs[0]['atoms']:.3f} | {to_stock * n_stock / n_contacts:.3f} | {speedup} | "
                     f"{fs[0]['memory_mb']:.1f} | {statistics.median(f['peak_rss_mb'] for f in fs):.1f} | {split} |")
    print("\n".join(table + notes))
    if a.record:
        record(a.record, table, notes, version)
    return 0


if __name__ == "__main__":
    sys.exit(main())
