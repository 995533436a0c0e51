"""Stick-slip events in a shear-cell time series (docs/model.md section 8).

A slip event is a maximal interval in which the wall moves faster than
`v_factor * v_D`; two such intervals are one event when the drive stress
does not rebuild between them by more than the noise threshold (the wall
only hesitated).  Its stress drop is the fall of the drive stress
K_D (x_D - x_w) (smooth: it integrates the wall motion) from the start to
the end of the interval.  An event counts when its drop exceeds
`noise_factor` times the granular noise: the rms of the grains' shear
stress on the wall about the drive stress (what the wall's inertia and the
discrete contacts add), measured over the whole series.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class SlipEvent:
    start: int          # row index
    end: int
    t_start: float
    t_end: float
    slip: float         # wall displacement during the event
    stress_drop: float  # drop of the drive stress (stress units)
    peak_velocity: float


def drive_stress(xd, xw, kd):
    return kd * (np.asarray(xd) - np.asarray(xw))


def granular_noise(tau, drive):
    return float(np.sqrt(np.mean((np.asarray(tau) - np.asarray(drive)) ** 2)))


def find_events(t, xd, xw, vx, tau, kd, vd, v_factor=3.0, noise_factor=3.0):
    """Slip events whose stress drop exceeds noise_factor * granular noise.
    Returns (events, noise)."""
    t, xw, vx = map(np.asarray, (t, xw, vx))
    drive = drive_stress(xd, xw, kd)
    noise = granular_noise(tau, drive)
    fast = vx > v_factor * vd
    threshold = noise_factor * noise
    intervals = []                       # [first fast row, last fast row]
    k, n = 0, len(t)
    while k < n:
        if not fast[k]:
            k += 1
            continue
        s = k
        while k < n and fast[k]:
            k += 1
        if intervals and drive[s] - drive[intervals[-1][1]] < threshold:
            intervals[-1][1] = k - 1     # no reloading in between: the same event
        else:
            intervals.append([s, k - 1])
    events = []
    for s, e in intervals:
        a, b = max(s - 1, 0), min(e + 1, n - 1)       # bracket the event by the slow rows
        drop = drive[a] - drive[b]
        if drop > threshold:
            events.append(SlipEvent(a, b, float(t[a]), float(t[b]), float(xw[b] - xw[a]), float(drop),
                                    float(vx[s:e + 1].max())))
    return events, noise


def main(argv=None):
    import csv
    import sys
    from dataclasses import asdict, fields
    from pathlib import Path

    from ..base.cliutil import ArgumentParser
    from ..readers.paramfile import read_params
    from ..readers.series import WALL, series
    ap = ArgumentParser(prog="python -m meltable_post.analysis.events",
                        description="slip events of a shear-cell run (examples/shear_cell/in.shear_cell), "
                                    "one line each; the regime of the run: meltable regime",
                        epilog="example: meltable events out/log.cell --csv out/events.csv")
    ap.add_argument("logs", nargs="+", metavar="LOG", help="LIGGGHTS log(s) of one run, in order")
    ap.add_argument("--params", help="deck variables file (kd, vd); default: params.in beside the first log")
    ap.add_argument("--v-factor", type=float, default=3.0,
                    help="a slip: the wall moves faster than this times v_D (default 3)")
    ap.add_argument("--noise-factor", type=float, default=3.0,
                    help="an event counts when its stress drop exceeds this times the granular noise (default 3)")
    ap.add_argument("--csv", help="also write the events to this CSV file")
    a = ap.parse_args(argv)
    if a.v_factor <= 0 or a.noise_factor < 0:
        raise ValueError("--v-factor must be > 0 and --noise-factor >= 0")
    params = a.params or str(Path(a.logs[0]).parent / "params.in")
    if not Path(params).is_file():
        raise FileNotFoundError(f"parameter file {params} not found (--params)")
    p = read_params(params)
    for k in ("kd", "vd"):
        if k not in p:
            raise ValueError(f"{params} lacks 'variable {k} equal ...' (--params)")
    for log in a.logs:
        if not Path(log).is_file():
            raise FileNotFoundError(f"log file {log} not found")
    s = series(a.logs)
    events, noise = find_events(s["Time"], s[WALL("driver_x")], s[WALL("wall_x")], s[WALL("wall_vx")],
                                s[WALL("tau")], p["kd"], p["vd"], a.v_factor, a.noise_factor)
    print(f"{len(events)} slip events (stress drop > {a.noise_factor:g} x granular noise {noise:.4g})")
    for k, e in enumerate(events, 1):
        print(f"{k:3d}  t {e.t_start:.6g} .. {e.t_end:.6g}  slip {e.slip:.4g}  stress drop {e.stress_drop:.4g}"
              f"  peak v {e.peak_velocity:.4g}")
    if a.csv:
        with open(a.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, [f.name for f in fields(SlipEvent)])
            w.writeheader()
            for e in events:
                w.writerow(asdict(e))
        print(f"wrote {a.csv}", file=sys.stderr)


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.analysis.events")
