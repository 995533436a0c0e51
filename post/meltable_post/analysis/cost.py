"""The cost of a sweep point before it runs (`meltable sweep run ... --estimate`).

A point's cost is its steps times its grains times the time one grain-step
takes on one core:

    core-seconds = nsteps x grains x ns_per_grain_step(cell) x PHASE_FACTOR[regime] x 1e-9

- nsteps follows from the time-step rule and the run's length (the sweep's
  plan: (sticks) (Delta/h) t_gamma over dt, or a --points row's length);
- grains: the size's packing (GRAINS);
- ns per grain-step: the loading phase measured on one idle core
  (NS_PER_GRAIN_STEP: docs/shear-cell.md, "Cost");
- PHASE_FACTOR: a melting run spends part of its steps in slips and with melt,
  which cost more per grain-step (more contacts, the melt's terms: 1.6-2.7
  times the loading phase in docs/performance.md), by the predicted regime.

The factors are the package's measurements of single phases, not of whole
runs; how well the model predicts whole runs is recorded in
docs/phase-diagram.md ("Cost").
"""
from __future__ import annotations

GRAINS = {("periodic", "quick"): 495, ("periodic", "paper"): 7371,
          ("walls", "quick"): 604, ("walls", "paper"): 5000}
NS_PER_GRAIN_STEP = {"periodic": 242.0, "walls": 203.0}     # loading, 1 rank (walls: per gouge grain)
PHASE_FACTOR = {"non_melting": 1.0, "cyclic": 1.3, "fully_melting": 1.8}


def point_core_seconds(nsteps: int, cell: str, size: str, predicted: str, ranks: int = 1,
                       grains: int | None = None) -> float:
    """Predicted core-seconds of one point (module doc); ranks add no work (the 2-rank
    speed-up of docs/performance.md is 1.45-2.0, so ranks x wall time stays near this)."""
    n = grains if grains is not None else GRAINS[(cell, size)]
    return nsteps * n * NS_PER_GRAIN_STEP[cell] * PHASE_FACTOR.get(predicted, 1.3) * 1e-9


def estimate_lines(rows) -> list[str]:
    """rows: (point name, nsteps, predicted regime, core-seconds); a line per point and the total."""
    out = [f"{'point':28s} {'steps':>10s} {'predicted':>14s} {'core-h':>8s}"]
    for name, nsteps, predicted, core in rows:
        out.append(f"{name:28s} {nsteps:10d} {predicted:>14s} {core / 3600:8.2f}")
    total = sum(r[3] for r in rows)
    out.append(f"{len(rows)} points: {total / 3600:.2f} core-hours predicted "
               "(meltable_post.cost; nothing was run or written)")
    return out
