#!/usr/bin/env python3
"""Benchmark: cost per atom-step of `pair_style gran model meltable` (no
melt) against stock `gran model hertz tangential history` on the same
prepared shear-cell packing, in the same invocation, alternating the two
models `--repeats` times.  Prints loop and pair times per atom-step and the
meltable/stock ratios (median over repeats).

    python3 bench/pair_cost.py [--nx 20 --nz 10 --layers 14 --steps 20000 --repeats 3 --np 1]
"""
from __future__ import annotations

import argparse
import re
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from meltable_post.drivers.run import STOCK_SHEAR, prepare_shear_cell, run_deck  # noqa: E402
from meltable_post.base.launch import lmp_executable  # noqa: E402


def timings(text):
    """(loop seconds, pair seconds, atoms, steps) of the last run in a log."""
    loops = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
    pairs = re.findall(r"^Pair\s+time \(%\) = ([\d.eE+-]+)", text, re.M)
    loop, steps, atoms = loops[-1]
    return float(loop), float(pairs[-1]), int(atoms), int(steps)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nx", type=int, default=20)
    ap.add_argument("--nz", type=int, default=10)
    ap.add_argument("--layers", type=int, default=14)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--lmp", default=None, help="lmp_meltable (default: $MELTABLE_LMP, else build/lmp_meltable)")
    a = ap.parse_args()
    lmp = a.lmp or lmp_executable()
    wd = tempfile.mkdtemp(prefix="meltable-bench-")
    geo, common = prepare_shear_cell(wd, seed=1, nranks=a.np, lmp=lmp, nx=a.nx, nz=a.nz, layers=a.layers)
    res = {"hertz": [], "meltable": []}
    for _ in range(a.repeats):
        for model in res:
            run_deck(STOCK_SHEAR / "in.shear", a.np, wd,
                     dict(common, data="prepared.data", model=model, nshear=a.steps, thermo_every=a.steps),
                     log=f"log.{model}", lmp=lmp)
            loop, pair, atoms, steps = timings((Path(wd) / f"log.{model}").read_text())
            res[model].append((loop / (atoms * steps), pair / (atoms * steps)))
    print(f"shear cell: {geo['n_atoms']} atoms, {a.steps} steps, {a.np} rank(s), {a.repeats} repeats")
    med = {m: (statistics.median(r[0] for r in v), statistics.median(r[1] for r in v)) for m, v in res.items()}
    for m, (loop, pair) in med.items():
        print(f"  {m:9s} loop {loop * 1e9:8.1f} ns/atom-step   pair {pair * 1e9:8.1f} ns/atom-step"
              f"   ({1 / loop / 1e6:.2f} M atom-steps/s)")
    print(f"  ratio meltable/stock: loop {med['meltable'][0] / med['hertz'][0]:.3f}"
          f"   pair {med['meltable'][1] / med['hertz'][1]:.3f}")
    shutil.rmtree(wd)


if __name__ == "__main__":
    main()
