#!/usr/bin/env python3
"""Soak: each regime's shear cell for a long run (default 10^6 steps) with the
invariants of bench/soak_check.py and the whole energy ledger (docs/model.md
section 4.5; docs/reliability.md, "Soak").

The three points of the paper preset at h/Delta = 0.1 in either cell (--cell):
- periodic (the default): the quick example's 495-grain packing; non-melting (G = 0.03,
  M = 0.8), cyclic (G = 1, M = 0.3) and fully melting (G = 30, M = 0.3), as the campaign of
  docs/phase-diagram.md classifies them;
- walls: the 604-grain packing (bench/records/2026-12-17-phase-diagram-walls.md):
  non-melting (G = 0.02, M = 0.8), cyclic (G = 1, M = 0.8) and fully melting (G = 30,
  M = 0.3, with `contain yes` so that the molten gouge keeps its gap).
Each
runs examples/shear_cell/in.shear_cell with the ledger's extra outputs (tests/decks/shear_cell.py
ledger_deck: the contacts dumped at the first and last step, every cumulative item in the thermo),
one point after the other, one rank each unless --np; a point with its result file is not run
again (resumable).  Prints one table of invariants and one of ledger terms.

    python bench/soak.py [--cell periodic] [--nsteps 1000000] [--dt-fraction 0.065] [--out /tmp/meltable-soak] [--points cyclic ...]
    python bench/soak.py --cell walls --points nonmelting --nsteps 200000 --dt-factor 0.5 --out DIR   # first order in dt
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "post"))
sys.path.insert(0, str(HERE.parent / "tests" / "decks"))
sys.path.insert(0, str(HERE))

from meltable_post.readers.logfile import read_thermo  # noqa: E402
from meltable_post.drivers.params import deck_variables, periodic_cell_params, shear_cell_params  # noqa: E402
from meltable_post.base.launch import lmp_executable  # noqa: E402
from meltable_post.drivers.run import prepare_periodic_cell, prepare_shear_cell, run_deck  # noqa: E402
from shear_cell import DECK, cell_ledger, ledger_deck  # noqa: E402
from soak_check import check  # noqa: E402

# each cell's three points at h/Delta = 0.1, classified as named by the campaigns
# (docs/phase-diagram.md for the periodic cell)
POINTS = {
    "walls": {"nonmelting": dict(G=0.02, M=0.8), "cyclic": dict(G=1.0, M=0.8),
              "fully": dict(G=30.0, M=0.3, wall_contain="yes")},
    "periodic": {"nonmelting": dict(G=0.03, M=0.8), "cyclic": dict(G=1.0, M=0.3),
                 "fully": dict(G=30.0, M=0.3)},
}
THERMO_EVERY = 1000
RUN_TIMEOUT_S = 12 * 3600     # a 10^6-step point takes 5-20 min on one core


def cell_params(pdir: Path, cell: str, point: dict, lmp: str) -> tuple[dict, dict]:
    """Prepare the cell's packing (seed 3, the quick example's) in pdir; (geometry, deck variables)."""
    if cell == "periodic":
        geo = prepare_periodic_cell(pdir, seed=3, lmp=lmp)
        p = shear_cell_params(h_over_delta=0.1, h=geo["h"], **point)
        p.update(periodic_cell_params(geo["h"], geo["area"], p["E"], p["sigma"]))
        return geo, p
    geo, _ = prepare_shear_cell(pdir, seed=3, lmp=lmp)
    return geo, shear_cell_params(h_over_delta=0.1, h=6.6, **point)


def run_point(root: Path, name: str, nsteps: int, nranks: int, lmp: str, dt_factor: float = 1.0,
              cell: str = "walls", dt_fraction: float | None = None) -> dict:
    """One soak point in root (resumable: a folder with its soak.json is read, not run);
    dt_fraction: the helper's time-step rule (default the preset's), before dt_factor."""
    point = dict(POINTS[cell][name], **({"dt_fraction": dt_fraction} if dt_fraction else {}))
    pdir = root / (f"{cell}_G{point['G']:g}_M{point['M']:g}_r0.1" + (f"_dtf{dt_fraction:g}" if dt_fraction else ""))
    result = pdir / "soak.json"
    if result.exists():
        return json.loads(result.read_text())
    pdir.mkdir(parents=True, exist_ok=True)
    geo, p = cell_params(pdir, cell, point, lmp)
    p["dt"] *= dt_factor
    (pdir / "params.in").write_text(deck_variables(p, nsteps, THERMO_EVERY, nsteps))
    (pdir / "in.ledger").write_text(ledger_deck(DECK.read_text()))
    t0 = time.time()
    try:
        run_deck(pdir / "in.ledger", nranks, pdir, {"data": "prepared.data", "params": "params.in", "out": "cell",
                                                    "restart_every": 0}, log="log.cell", lmp=lmp,
                timeout=RUN_TIMEOUT_S)
    except Exception as e:          # a named stop of the wall fix is a result, checked below
        print(f"{name}: the run stopped: {str(e)[-300:]}", file=sys.stderr)
    out = {**check(pdir), "regime": name, "cell": cell, "wall_s": round(time.time() - t0, 1)}
    th = read_thermo(str(pdir / "log.cell"))[-1]
    if out["complete"]:
        out["ledger"] = {k: float(v) for k, v in cell_ledger(pdir, geo, p, th, 0, nsteps).items()}
    result.write_text(json.dumps(out, indent=1))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nsteps", type=int, default=1_000_000)
    ap.add_argument("--out", default="/tmp/meltable-soak")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--cell", choices=sorted(POINTS), default="periodic")
    ap.add_argument("--points", nargs="+", choices=sorted(POINTS["periodic"]), default=list(POINTS["periodic"]))
    ap.add_argument("--dt-fraction", type=float,
                    help="the helper's dt_fraction (default the preset's; the sweeps of docs/phase-diagram.md use 0.065)")
    ap.add_argument("--dt-factor", type=float, default=1.0,
                    help="time step times this (the ledger's mismatch is first order in dt)")
    ap.add_argument("--lmp", default=None)
    a = ap.parse_args()
    lmp = a.lmp or lmp_executable()
    rows = [run_point(Path(a.out), name, a.nsteps, a.np, lmp, a.dt_factor, a.cell, a.dt_fraction) for name in a.points]
    print("| point | steps | wall s | ended | finite | lost atoms | min gap | melt in [0, f R] | min T - theta_0 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ended = "complete" if r["complete"] else ("wall fix's named error" if r["named_stop"] else "OTHER")
        print(f"| {r['regime']} | {r['steps']} | {r['wall_s']} | {ended} | {r['finite']} | {r['lost']} | "
              f"{r['gap_min']:.2f} | {r['melt_in_range']} | {r['temp_min_minus_theta0']:.3g} |")
    terms = ("work", "dmech", "du", "dash", "dheat", "lost", "melt_release", "break_release", "stiffness")
    print("\n| point | " + " | ".join(terms) + " | mismatch / W_driver | min power | min T - theta_0 (every step) |")
    print("|---" * (len(terms) + 4) + "|")
    for r in rows:
        if "ledger" in r:
            g = r["ledger"]
            print(f"| {r['regime']} | " + " | ".join(f"{g[k]:.4g}" for k in terms) +
                  f" | {g['mismatch']:.3%} | {g['power_min']:.3g} | {g['temp_min'] - g['theta0']:.3g} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
