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
