"""Slip events and the regime of one shear-cell run (model section 8).

Reads the thermo of examples/shear_cell/in.shear_cell (one or more logs of
the same run in order, e.g. a run and its continuations from restart files)
by column NAME (`COLUMNS`), finds the slip events with
meltable_post.analysis.events.find_events, describes each one and classifies the run:

- every slip event: start and end (step, time, t/t_gamma), stress drop
  (drive stress K_D (x_D - x_w), also over sigma), slip, peak wall velocity
  v* (and v*/v_D), peak melt volume fraction from the slip to the next
  melting slip, theta_hat = (theta_bar - theta_0)/dtheta_m at the start, at
  the end, its peak and its minimum before the next melting slip, bonds and
  (when the deck outputs them) the clusters and largest cluster at the start
  and the end, and the time to the next event in t_gamma = h0/v_D (h0 the
  initial gap, as in meltable_post.plots.plot_cell);
- the peak of the grains' shear stress on the wall in the stick before each
  slip (`peak_step`):
  the bonds, clusters and largest cluster there (`*_at_peak`) and the bonds
  broken from there to the slip's end.  Welds that a slip crushes break as
  the stress passes its peak, before the wall is fast enough for the slip to
  be detected, so the counts at the start alone miss them; a slip *starts
  welded* when the largest cluster at its peak has at least
  `welded_min_cluster` grains (summary `slips_starting_welded`);
- a slip *melts* when its peak melt fraction exceeds `melt_min`;
- after each melting slip, the interval up to the next melting slip (or the
  end of the run) is labelled:
    not_refrozen     the melt fraction never falls to `refrozen_max`
    refrozen_hot     it refreezes, but theta_hat stays above `theta_cooled`
    refrozen_cooled  it refreezes and theta_hat falls to `theta_cooled`
  The last interval (the run's tail) counts only if it lasts at least
  `tail_min_t_gamma` or is already refrozen_cooled (a conclusive state).
- the run's class (model section 8):
    non_melting    the melt fraction never exceeds `melt_min`, over at least
                   `min_slips` slip events (with fewer, undetermined)
    fully_melting  most labelled intervals are not_refrozen (or melt persists
                   over the last `tail_min_t_gamma` of a run without events)
    intermediate   most are refrozen_hot (t_c ~ t_stick: the melt refreezes
                   but theta_bar does not return toward theta_0)
    cyclic         most are refrozen_cooled
    undetermined   the run melts but no interval after a melting slip can be
                   judged (e.g. it ended during or just after the slip)
  A run that the wall fix stopped because the gouge melted through
  (MELT_THROUGH_ERRORS: a molten grain passed through a wall, or the gap fell
  below a wall-grain diameter) with melt above `refrozen_max` at its end
  ends molten: its last interval is judged not_refrozen whatever its length
  (and with no melting slip at all the run is fully_melting).
  A tie goes to the label of the later interval.

The thresholds are the fields of `Thresholds` (CLI options of the same
names).  Writes DIR/events.csv and DIR/summary.json.

    python -m meltable_post.analysis.regime log.cell [log.resume1 ...] --params params.in --out DIR
"""
from __future__ import annotations

import csv
import json
import math
import sys
from collections import Counter
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from ..base.atomic import replacing, write_text
from .conditions import CYCLIC, FULLY_MELTING, INTERMEDIATE, NON_MELTING
from .events import find_events
from ..readers.logfile import read_thermo
from ..readers.outputs import CLUSTER_BOND, MELT_LAYER, WALL_SHEAR_SPRING
from .conditions import TAU_P_OVER_SIGMA
from ..readers.paramfile import read_params
from ..base.cliutil import ArgumentParser

UNDETERMINED = "undetermined"

# Logical quantity -> thermo header in examples/shear_cell/in.shear_cell (LIGGGHTS
# prints the first 8 characters of a c_/f_/v_ ID, without the prefix).
COLUMNS = {
    "step": "Step",
    "time": "Time",
    "x_driver": "wall[1]",        # fix wall/shear/spring output 1
    "x_wall": "wall[2]",          # output 2
    "v_wall": "wall[3]",          # output 3
    "tau": "wall[5]",             # output 5: grains' shear stress on the wall
    "tau_over_sigma": "wall[6]",  # output 6
    "gap": "wall[8]",             # output 8
    "theta_hat": "theta_ha",      # v_theta_hat = (f_heat[1] - theta0)/dtheta_m
    "theta_max": "heat[2]",       # fix melt/layer output 2
    "melt_fraction": "heat[3]",   # output 3
    "bonds": "heat[9]",           # output 9
}
CLUSTER_IDS = ("cl", "clus", "cb")
# Read when present: compute cluster/bond outputs 1 and 2 under a few short IDs
# (c_cl[1] prints as "cl[1]"; an ID longer than 4 characters would be cut off with its index).
OPTIONAL_COLUMNS = {
    "clusters": tuple(CLUSTER_BOND.of(i)("clusters") for i in CLUSTER_IDS),
    "largest_cluster": tuple(CLUSTER_BOND.of(i)("largest") for i in CLUSTER_IDS),
    # fix melt/layer (ID heat) cumulative break counts, when the deck prints them
    "broken_tension": (MELT_LAYER.of("heat")("bonds_broken_tension"),),
    "broken_shear": (MELT_LAYER.of("heat")("bonds_broken_shear"),),
    # the cell's quantities (cell_fields), as examples/shear_cell/in.shear_cell prints them
    "atoms": ("Atoms",),
    "theta_min_grain": ("coldest",),
    "grain_volume": ("vg",),
    "wall_grain_volume": ("vw",),
    "area": ("A",),
    "heat_asked": (WALL_SHEAR_SPRING.of("wall")("heat_lost"),),
    "heat_removed": (MELT_LAYER.of("heat")("heat_removed"),),
    "heat_generated": (MELT_LAYER.of("heat")("heat_generated"),),
    "viscous_heat": (MELT_LAYER.of("heat")("viscous_heat"),),
}


@dataclass
class Thresholds:
    v_factor: float = 3.0          # a slip: wall faster than v_factor v_D (events.find_events)
    noise_factor: float = 3.0      # ... with a drop above noise_factor x granular noise
    melt_min: float = 0.01         # a slip melts: peak melt volume fraction above this
    refrozen_max: float = 0.01     # refrozen: the melt fraction falls to this or below
    theta_cooled: float = 0.3      # cooled: (theta_bar - theta_0)/dtheta_m falls to this or below
    tail_min_t_gamma: float = 3.0  # the run's tail is judged if it lasts at least this long
    min_slips: float = 1.0         # non-melting needs at least this many slip events (else too short to tell)
    welded_min_cluster: float = 10.0  # a slip starts welded: largest cluster at the stress peak of at least this


class RegimeError(ValueError):
    pass


# The wall fix's errors when the gouge melts through (src_meltable/fix_wall_shear_spring.cpp): a
# molten grain's core passes between the wall grains, or the gap falls below a wall-grain diameter.
# A run stopped by one of them with melt present ends molten: its last interval is not_refrozen.
MELT_THROUGH_ERRORS = ("passed through a wall", "fell below a wall-grain diameter")


def melt_through_error(logs) -> str | None:
    """The wall fix's melt-through ERROR line of the last log, if the run ended with one."""
    if not logs:
        return None
    text = Path(logs[-1]).read_text(errors="replace")
    for line in text.splitlines():
        if line.startswith("ERROR: fix wall/shear/spring:") and any(m in line for m in MELT_THROUGH_ERRORS):
            return line.strip()
    return None


def read_series(logs, columns=None) -> dict:
    """Join the shear-cell thermo blocks of `logs` (in order) into one series
    keyed by logical name.  A block starting at step s replaces the rows at
    steps >= s before it (a continuation from a restart written at step s)."""
    columns = dict(COLUMNS, **(columns or {}))
    segments = []
    for log in logs:
        if not Path(log).is_file():
            raise RegimeError(f"regime: log file '{log}' not found")
        for block in read_thermo(str(log)):
            if columns["tau"] in block and block.nrows:
                segments.append(block)
    if not segments:
        raise RegimeError(f"regime: no thermo block with column '{columns['tau']}' in {', '.join(map(str, logs))}")
    names = {}
    for name, header in columns.items():
        if header not in segments[0]:
            raise RegimeError(f"regime: thermo column '{header}' ({name}) missing; the log has: "
                              + " ".join(segments[0].keys()))
        names[name] = header
    for name, candidates in OPTIONAL_COLUMNS.items():
        for header in candidates:
            if all(header in s for s in segments):
                names[name] = header
                break
    out = {name: np.empty(0) for name in names}
    for seg in segments:
        steps = seg[names["step"]]
        keep = out["step"] < steps[0]
        for name, header in names.items():
            if header not in seg:
                raise RegimeError(f"regime: thermo column '{header}' ({name}) missing in a later block")
            out[name] = np.concatenate([out[name][keep], seg[header]])
    return out


def _f(x):
    x = float(x)
    return None if not math.isfinite(x) else x


def event_row(k: int, events, series: dict, tn, peak_melt, melts, melting_rows, kd, vd, sigma) -> dict:
    """One row of events.csv: slip k (events.find_events) with the melt, heat, bonds, gap and
    clusters around it; its interval after the slip is filled by interval_label."""
    step, melt, theta, n = series["step"], series["melt_fraction"], series["theta_hat"], len(series["time"])
    ev = events[k]
    # the peak of the grains' shear stress in the stick before the slip: where welds crush
    stick_start = events[k - 1].end if k > 0 else 0
    peak = stick_start + int(np.argmax(series["tau"][stick_start:ev.start + 1]))
    nxt_any = events[k + 1].start if k + 1 < len(events) else None
    later_melting = [r for r in melting_rows if r > ev.start]
    nxt_melt = later_melting[0] if later_melting else None
    stop = nxt_melt if nxt_melt is not None else n
    after = slice(ev.end, max(stop, ev.end + 1))
    row = {
        "event": k + 1,
        "start_step": int(step[ev.start]), "end_step": int(step[ev.end]),
        "t_start": ev.t_start, "t_end": ev.t_end,
        "t_start_t_gamma": float(tn[ev.start]), "t_end_t_gamma": float(tn[ev.end]),
        "stress_drop": ev.stress_drop, "stress_drop_over_sigma": ev.stress_drop / sigma,
        "peak_drive_stress_over_sigma": float(kd * (series["x_driver"][ev.start] - series["x_wall"][ev.start])) / sigma,
        "slip": ev.slip, "v_star": ev.peak_velocity, "v_star_over_v_D": ev.peak_velocity / vd,
        "peak_melt_fraction": peak_melt[k], "melts": bool(melts[k]),
        "theta_hat_before": float(theta[ev.start]), "theta_hat_after": float(theta[ev.end]),
        "theta_hat_peak": float(theta[ev.start:stop].max()),
        "theta_hat_min_before_next": float(theta[after].min()),
        "melt_min_before_next": float(melt[after].min()),
        "bonds_before": float(series["bonds"][ev.start]), "bonds_after": float(series["bonds"][ev.end]),
        "bonds_at_peak": float(series["bonds"][peak]), "peak_step": int(step[peak]),
        "bonds_broken": None, "bonds_broken_before_next": None, "bonds_broken_from_peak": None,
        "gap_before": float(series["gap"][ev.start]), "gap_after": float(series["gap"][ev.end]),
        "clusters_before": None, "clusters_after": None,
        "largest_cluster_before": None, "largest_cluster_after": None,
        "clusters_at_peak": None, "largest_cluster_at_peak": None,
        "to_next_t_gamma": float(tn[nxt_any] - tn[ev.start]) if nxt_any is not None else None,
        "to_next_melting_t_gamma": (float(tn[nxt_melt] - tn[ev.start])
                                    if melts[k] and nxt_melt is not None else None),
        "interval": None,
    }
    for name in ("clusters", "largest_cluster"):
        if name in series:
            row[f"{name}_before"] = float(series[name][ev.start])
            row[f"{name}_after"] = float(series[name][ev.end])
            row[f"{name}_at_peak"] = float(series[name][peak])
    if "broken_tension" in series and "broken_shear" in series:
        broken = series["broken_tension"] + series["broken_shear"]
        row["bonds_broken"] = float(broken[ev.end] - broken[ev.start])
        row["bonds_broken_from_peak"] = float(broken[ev.end] - broken[peak])
        if nxt_any is not None:
            row["bonds_broken_before_next"] = float(broken[nxt_any] - broken[ev.end])
    return row


def interval_label(row: dict, ev, tail: bool, tn, melt, th: Thresholds, melted_through) -> str | None:
    """Sets row["interval"], the interval after a melting slip (not_refrozen, refrozen_hot,
    refrozen_cooled); returns the label where it is judged, else None.  tail: no melting
    slip follows."""
    refrozen = row["melt_min_before_next"] <= th.refrozen_max
    cooled = row["theta_hat_min_before_next"] <= th.theta_cooled
    label = "not_refrozen" if not refrozen else ("refrozen_cooled" if cooled else "refrozen_hot")
    through = tail and melted_through is not None and melt[-1] > th.refrozen_max
    if through:
        label = "not_refrozen"
    judged = (not tail or through or tn[-1] - tn[ev.end] >= th.tail_min_t_gamma
              or label == "refrozen_cooled")
    row["interval"] = (f"{label} (melted through)" if through else
                       label if judged else f"{label} (tail too short, not judged)")
    return label if judged else None


def classify(melt, tn, labels, n_events: int, melting_rows, th: Thresholds, melted_through) -> tuple[str, list]:
    """The run's regime and its reasons, from the judged interval labels (module doc)."""
    reasons = []
    max_melt = float(melt.max())
    if max_melt <= th.melt_min and n_events >= th.min_slips:
        regime = NON_MELTING
        reasons.append(f"the melt fraction never exceeds {th.melt_min:g} (max {max_melt:.3g}) "
                       f"over {n_events} slip events")
    elif max_melt <= th.melt_min:
        regime = UNDETERMINED
        reasons.append(f"no melt, but only {n_events} slip events (min_slips {th.min_slips:g}): too short to tell")
    elif labels:
        counts = Counter(labels)
        best = max(counts.values())
        winners = [lab for lab in counts if counts[lab] == best]
        label = [lab for lab in labels if lab in winners][-1]
        regime = {"not_refrozen": FULLY_MELTING, "refrozen_hot": INTERMEDIATE,
                  "refrozen_cooled": CYCLIC}[label]
        reasons.append("intervals after melting slips: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    else:
        tail = tn >= tn[-1] - th.tail_min_t_gamma
        if not melting_rows and tn[-1] - tn[0] >= th.tail_min_t_gamma and melt[tail].min() > th.refrozen_max:
            regime = FULLY_MELTING
            reasons.append(f"melt persists (> {th.refrozen_max:g}) over the last {th.tail_min_t_gamma:g} t_gamma "
                           "without melting slips")
        elif not melting_rows and melted_through is not None and melt[-1] > th.refrozen_max:
            regime = FULLY_MELTING
            reasons.append("the gouge melted through before a melting slip")
        else:
            regime = UNDETERMINED
            reasons.append("the run melts but no interval after a melting slip can be judged")
    if melted_through is not None:
        reasons.append(f"the run ended as the gouge melted through (melt fraction {float(melt[-1]):.3g}): "
                       f"{melted_through}")
    return regime, reasons


def cooling_efold(rows) -> float | None:
    """The median e-folding time, in t_gamma, of theta_hat from the end of a melting slip to its
    lowest value before the next slip: (t_next - t_end) / ln(theta_after/theta_min), over the
    intervals where theta_hat falls (None where none does)."""
    vals = []
    for r in rows:
        if not r["melts"] or r["to_next_t_gamma"] is None:
            continue
        th0, th1 = r["theta_hat_after"], r["theta_hat_min_before_next"]
        span = r["to_next_t_gamma"] - (r["t_end_t_gamma"] - r["t_start_t_gamma"])
        if th1 > 0 and th0 > th1 and span > 0:
            vals.append(span / math.log(th0 / th1))
    return _f(np.median(vals)) if vals else None


def run_summary(regime, reasons, rows, labels, melts, series, tn, t_gamma, noise, th, melted_through) -> dict:
    """summary.json's fields of meltable_post.analysis.regime (module doc)."""
    def median(key, only_melting):
        vals = [r[key] for r in rows if r[key] is not None and (r["melts"] or not only_melting)]
        return _f(np.median(vals)) if vals else None

    melted = regime not in (NON_MELTING,)
    step = series["step"]
    return {
        "regime": regime,
        "reasons": reasons,
        "events": len(rows),
        "melting_events": int(sum(melts)),
        "interval_labels": dict(Counter(labels)),
        "recurrence_t_gamma": (median("to_next_melting_t_gamma", True) if melted and sum(melts) >= 2
                               else median("to_next_t_gamma", False)),
        "v_star_over_v_D": median("v_star_over_v_D", melted and any(melts)),
        "stress_drop_over_sigma": median("stress_drop_over_sigma", melted and any(melts)),
        "max_melt_fraction": float(series["melt_fraction"].max()),
        # the gap at the start of successive slips: its mean change per cycle (None below 2 slips)
        "gap_drift_per_cycle": (_f((rows[-1]["gap_before"] - rows[0]["gap_before"]) / (len(rows) - 1))
                                if len(rows) >= 2 else None),
        "granular_noise": noise,
        # how fast the fault cools after a melting slip (compare the model's t_c, section 8)
        "cooling_efold_t_gamma": cooling_efold(rows),
        "t_gamma": float(t_gamma),
        "duration_t_gamma": float(tn[-1] - tn[0]),
        "first_step": int(step[0]), "last_step": int(step[-1]),
        "thresholds": asdict(th),
        "has_clusters": "largest_cluster" in series,
        # slips whose stress peak had a welded cluster of welded_min_cluster grains or more (None without clusters)
        "slips_starting_welded": (sum(1 for r in rows if r["largest_cluster_at_peak"] >= th.welded_min_cluster)
                                  if "largest_cluster" in series else None),
        "melted_through": melted_through,
    }


def analyse(series: dict, kd: float, vd: float, sigma: float = 1.0, thresholds: Thresholds | None = None,
            melted_through: str | None = None) -> dict:
    """Events and class of one run (module doc).  Returns {"events": [...], "summary": {...}}.

    melted_through: the wall fix's melt-through error that ended the run (melt_through_error);
    with melt above refrozen_max at the end, the run's last interval is judged not_refrozen."""
    th = thresholds or Thresholds()
    t = series["time"]
    n = len(t)
    if n < 3:
        raise RegimeError(f"regime: only {n} thermo rows; need at least 3")
    t_gamma = series["gap"][0] / vd
    tn = t / t_gamma
    melt = series["melt_fraction"]
    events, noise = find_events(t, series["x_driver"], series["x_wall"], series["v_wall"], series["tau"],
                                kd, vd, v_factor=th.v_factor, noise_factor=th.noise_factor)
    # peak melt from the slip to the next slip (melting or not: the next event bounds the slip's own melt)
    peak_melt = [float(melt[ev.start:(events[k + 1].start if k + 1 < len(events) else n)].max())
                 for k, ev in enumerate(events)]
    melts = [pm > th.melt_min for pm in peak_melt]
    melting_rows = [ev.start for ev, m in zip(events, melts) if m]
    rows, labels = [], []
    for k, ev in enumerate(events):
        row = event_row(k, events, series, tn, peak_melt, melts, melting_rows, kd, vd, sigma)
        if melts[k]:
            tail = not [r for r in melting_rows if r > ev.start]
            label = interval_label(row, ev, tail, tn, melt, th, melted_through)
            if label:
                labels.append(label)
        rows.append(row)
    regime, reasons = classify(melt, tn, labels, len(events), melting_rows, th, melted_through)
    if regime == UNDETERMINED:
        reasons.append(length_hint(float(tn[-1] - tn[0]), TAU_P_OVER_SIGMA * sigma / (kd * vd) / t_gamma))
    summary = run_summary(regime, reasons, rows, labels, melts, series, tn, t_gamma, noise, th, melted_through)
    return {"events": rows, "summary": summary}


def length_hint(duration_t_gamma: float, t_stick_t_gamma: float, sticks: int = 4) -> str:
    """What an undetermined run needs: `sticks` sticks of t_stick = tau_p/(K_D v_D)
    (the preset's tau_p), in t_gamma."""
    need = sticks * t_stick_t_gamma
    return (f"run longer: {duration_t_gamma:.3g} t_gamma ran, a stick lasts about {t_stick_t_gamma:.3g} t_gamma "
            f"(tau_p/(K_D v_D)), so {sticks} sticks need about {need:.3g} t_gamma "
            f"({max(need / duration_t_gamma, 1.0):.2g} times this run)")


EVENT_FIELDS = ["event", "start_step", "end_step", "t_start", "t_end", "t_start_t_gamma", "t_end_t_gamma",
                "stress_drop", "stress_drop_over_sigma", "peak_drive_stress_over_sigma", "slip", "v_star",
                "v_star_over_v_D", "peak_melt_fraction", "melts", "theta_hat_before", "theta_hat_after",
                "theta_hat_peak", "theta_hat_min_before_next", "melt_min_before_next", "bonds_before",
                "bonds_after", "bonds_broken", "bonds_broken_before_next", "gap_before", "gap_after",
                "clusters_before", "clusters_after", "largest_cluster_before",
                "largest_cluster_after", "peak_step", "bonds_at_peak", "clusters_at_peak",
                "largest_cluster_at_peak", "bonds_broken_from_peak", "to_next_t_gamma", "to_next_melting_t_gamma", "interval"]


def write_outputs(result: dict, out_dir, extra: dict | None = None) -> dict:
    """events.csv and summary.json in out_dir; returns the summary written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with replacing(out / "events.csv") as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=EVENT_FIELDS)
        w.writeheader()
        for row in result["events"]:
            w.writerow({k: ("" if row[k] is None else row[k]) for k in EVENT_FIELDS})
    summary = dict(extra or {}, **result["summary"])
    write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")   # last, and whole
    return summary


def cell_fields(series: dict, p: dict, events: list) -> dict:
    """The cell's summary fields (None where the log lacks a column):
    cell ("periodic" or "walls", the parameter file's periodic), lost_atoms,
    height_min_ratio (the smallest gap over its value before the first slip),
    packing_fraction_max (the grains' whole volume, cores and melt, over the
    smallest volume A h; in the walled cell half of each wall grain lies
    between the walls' centre planes), heat_loss_ratio (the heat fix
    melt/layer removed over what q_b asked), theta_min (the coldest grain
    over the run, (theta - theta_0)/dtheta_m) and viscous_share (the melt
    drag's part of the heat the contacts made over the run)."""
    def has(*names):
        return all(n in series for n in names)

    gap = series["gap"]
    gap0 = events[0]["gap_before"] if events else float(gap[0])
    out = {"cell": "periodic" if p.get("periodic", 0) > 0 else "walls",
           "lost_atoms": int(series["atoms"][0] - series["atoms"][-1]) if has("atoms") else None,
           "height_min_ratio": _f(gap.min() / gap0),
           "packing_fraction_max": None, "heat_loss_ratio": None, "theta_min": None, "viscous_share": None}
    if has("grain_volume", "wall_grain_volume", "area"):
        inside = series["grain_volume"][-1] + 0.5 * series["wall_grain_volume"][-1]
        out["packing_fraction_max"] = _f(inside / (series["area"][-1] * gap.min()))
    if has("heat_asked", "heat_removed") and series["heat_asked"][-1] > 0:
        out["heat_loss_ratio"] = _f(series["heat_removed"][-1] / series["heat_asked"][-1])
    if has("viscous_heat", "heat_generated"):
        made = series["heat_generated"][-1] - series["heat_generated"][0]
        out["viscous_share"] = _f((series["viscous_heat"][-1] - series["viscous_heat"][0]) / made) if made > 0 else None
    if has("theta_min_grain") and "theta_m" in p:
        theta0 = p.get("theta0", 0.0)
        out["theta_min"] = _f((series["theta_min_grain"].min() - theta0) / (p["theta_m"] - theta0))
    return out


def analyse_logs(logs, params_path, thresholds=None, columns=None) -> dict:
    for log in logs:
        if not Path(log).is_file():
            raise RegimeError(f"regime: log file '{log}' not found")
    if not Path(params_path).is_file():
        raise RegimeError(f"regime: parameter file '{params_path}' not found (--params)")
    p = read_params(params_path)
    missing = [k for k in ("kd", "vd") if k not in p]
    if missing:
        raise RegimeError(f"regime: parameter file '{params_path}' lacks 'variable {missing[0]} equal ...'")
    series = read_series(logs, columns)
    result = analyse(series, p["kd"], p["vd"], p.get("sigma", 1.0), thresholds, melt_through_error(logs))
    result["summary"].update(cell_fields(series, p, result["events"]))
    return result


def main(argv=None):
    ap = ArgumentParser(prog="python -m meltable_post.analysis.regime",
                                 description="slip events and regime of a shear-cell run "
                                             "(writes OUT/events.csv and OUT/summary.json)")
    ap.add_argument("logs", nargs="+", metavar="LOG", help="LIGGGHTS log(s) of one run, in order")
    ap.add_argument("--params", help="deck variables file (kd, vd, sigma); default: params.in beside the first log")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--column", action="append", default=[], metavar="NAME=HEADER",
                    help="thermo header of a quantity (names: " + ", ".join(COLUMNS) + ")")
    for f in fields(Thresholds):
        ap.add_argument("--" + f.name.replace("_", "-"), type=float, default=f.default,
                        help=f"threshold {f.name} (default %(default)g; see the module doc)")
    a = ap.parse_args(argv)
    try:
        columns = {}
        for item in a.column:
            name, sep, header = item.partition("=")
            if not sep or name not in COLUMNS:
                raise RegimeError(f"regime: --column '{item}': expected NAME=HEADER with NAME one of "
                                  + ", ".join(COLUMNS))
            columns[name] = header
        th = Thresholds(**{f.name: getattr(a, f.name) for f in fields(Thresholds)})
        params = a.params or str(Path(a.logs[0]).parent / "params.in")
        result = analyse_logs(a.logs, params, th, columns)
        s = write_outputs(result, a.out, {"logs": [str(x) for x in a.logs]})
    except (RegimeError, OSError) as err:
        sys.exit(f"error: {err}")
    rec = s["recurrence_t_gamma"]
    print(f"{s['regime']}: {s['events']} slip events ({s['melting_events']} melting), "
          f"recurrence {'-' if rec is None else f'{rec:.3g}'} t_gamma; wrote {a.out}/events.csv, {a.out}/summary.json")


if __name__ == "__main__":
    main()
