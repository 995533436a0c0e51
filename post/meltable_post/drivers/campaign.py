"""A campaign's small results, published from a sweep folder into the repository.

A sweep folder holds each point's logs, dumps and restart files, which are
too large to commit.  `publish` copies what the figures and tables need,
point by point as they finish, into a folder of its own (for the campaign
of the phase diagram, docs/data/campaign):

    DEST/<point>/summary.json   the point's summary, with core_s added
    DEST/<point>/events.csv     its slip events
    DEST/<point>/params.json    its settings, deck variables and C1-C3
    DEST/<point>/series.csv     its time series, at most MAX_SERIES_ROWS rows

`meltable sweep collect DEST` then redraws every table and figure from
these files alone (it reads series.csv where a point has no logs).  Every
file is written to a temporary name first and renamed, so a killed publish
leaves whole files only.

    python -m meltable_post.sweep publish SWEEP_DIR DEST
"""
from __future__ import annotations

import csv
import json
import math
import re
from pathlib import Path

import numpy as np

from ..base import atomic

from ..readers.logfile import loop_core_seconds
from ..analysis.regime import RegimeError, read_series

POINT_FILES = ("events.csv", "params.json")
SERIES_COLUMNS = ("t_over_t_gamma", "tau_over_sigma", "theta_hat", "melt_fraction", "gap")
MAX_SERIES_ROWS = 1500


def run_logs(run_dir: Path) -> list[Path]:
    """A run's logs in order: log.cell, then its continuations log.resume<k> by k."""
    run_dir = Path(run_dir)
    logs = [run_dir / "log.cell"] if (run_dir / "log.cell").exists() else []
    resumes = sorted((int(m.group(1)), f) for f in run_dir.glob("log.resume*")
                     if (m := re.fullmatch(r"log\.resume(\d+)", f.name)))
    return logs + [f for _, f in resumes]


def read_events(run_dir: Path) -> list[dict]:
    """A run's events.csv (meltable_post.analysis.regime) as rows of strings; [] without one."""
    f = Path(run_dir) / "events.csv"
    if not f.is_file():
        return []
    with open(f) as fh:
        return list(csv.DictReader(fh))


def series_table(series: dict, vd: float) -> dict:
    """The columns SERIES_COLUMNS of a point's series (meltable_post.analysis.regime.read_series), with
    time in t_gamma = gap(0)/v_D, every k-th row so that at most MAX_SERIES_ROWS remain (the
    last row kept)."""
    t_gamma = series["gap"][0] / vd
    n = len(series["time"])
    stride = max(1, math.ceil(n / MAX_SERIES_ROWS))
    rows = np.unique(np.append(np.arange(0, n, stride), n - 1))
    full = {"t_over_t_gamma": series["time"] / t_gamma, "tau_over_sigma": series["tau_over_sigma"],
            "theta_hat": series["theta_hat"], "melt_fraction": series["melt_fraction"], "gap": series["gap"]}
    return {k: np.asarray(full[k])[rows] for k in SERIES_COLUMNS}


def series_csv(table: dict) -> str:
    lines = [",".join(SERIES_COLUMNS)]
    for row in zip(*(table[k] for k in SERIES_COLUMNS)):
        lines.append(",".join(f"{v:.6g}" for v in row))
    return "\n".join(lines) + "\n"


def read_series_csv(path: Path) -> dict:
    """A published series.csv as {column: array}."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    missing = [k for k in SERIES_COLUMNS if k not in (data.dtype.names or ())]
    if missing:
        raise RegimeError(f"campaign: {path} lacks the columns {', '.join(missing)}")
    return {k: np.atleast_1d(data[k]) for k in SERIES_COLUMNS}


def point_series(pdir: Path) -> dict:
    """A point's SERIES_COLUMNS: from its logs (a sweep folder) or its series.csv (published)."""
    pdir = Path(pdir)
    summary = json.loads((pdir / "summary.json").read_text())
    logs = [pdir / f for f in summary.get("logs") or []]
    if logs and all(f.is_file() for f in logs):
        vd = json.loads((pdir / "params.json").read_text())["deck_variables"]["vd"]
        return series_table(read_series(logs), vd)
    if (pdir / "series.csv").is_file():
        return read_series_csv(pdir / "series.csv")
    raise RegimeError(f"campaign: {pdir} has neither its logs nor a series.csv")


def publish_point(pdir: Path, dest: Path) -> Path:
    """Copy one finished point's small results into dest/<point>/ (module doc)."""
    pdir, out = Path(pdir), Path(dest) / Path(pdir).name
    out.mkdir(parents=True, exist_ok=True)
    summary = json.loads((pdir / "summary.json").read_text())
    logs = [pdir / f for f in summary.get("logs") or []]
    if "core_s" not in summary and logs and all(f.is_file() for f in logs):
        summary["core_s"] = sum(loop_core_seconds(str(f)) for f in logs)
    for name in POINT_FILES:
        if (pdir / name).is_file():
            atomic.copy(pdir / name, out / name)
    atomic.write_text(out / "series.csv", series_csv(point_series(pdir)))
    atomic.write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")   # last: marks it published
    return out


def publish(sweep_dir: Path, dest: Path) -> list[str]:
    """Publish every finished point of sweep_dir that dest lacks or holds older; returns their names."""
    done = []
    for sj in sorted(Path(sweep_dir).glob("*/summary.json")):
        target = Path(dest) / sj.parent.name / "summary.json"
        if target.is_file() and target.stat().st_mtime >= sj.stat().st_mtime:
            continue
        publish_point(sj.parent, dest)
        done.append(sj.parent.name)
    return done


def cycle_times(events: list[dict], series: dict, G: float, M: float) -> dict | None:
    """The four times the paper marks on a cyclic run (its Fig. 3b), in t_gamma, for the
    first melting slip that has a next slip, after the run's first slip where there is one (the
    first starts from the unsheared packing), else None:

        t_slip      the slip's duration (events.csv: t_start_t_gamma to t_end_t_gamma)
        t_theta_m   from the slip's start to the first row where theta_hat reaches 1 within
                    the slip and the stick after it, or to its largest theta_hat there
        t_stick     from the slip's end to the next slip's start
        t_c         the cooling time rho c_p h^2/k_s = G t_m = (G/M) t_gamma (model section 8)

    with the start times (slip_start, slip_end, next_start) that place them."""
    t, theta = series["t_over_t_gamma"], series["theta_hat"]
    order = list(range(1, len(events) - 1)) + [0]
    for k in order[:max(0, len(events) - 1)]:
        ev = events[k]
        if str(ev.get("melts")) not in ("True", "1", "true"):
            continue
        t0, t1 = float(ev["t_start_t_gamma"]), float(ev["t_end_t_gamma"])
        t2 = float(events[k + 1]["t_start_t_gamma"])
        inside = (t >= t0) & (t < t2)
        if not inside.any():
            continue
        hot = np.flatnonzero(inside & (theta >= 1.0))
        t_m = t[hot[0]] if hot.size else t[inside][np.argmax(theta[inside])]
        return {"event": int(ev["event"]), "slip_start": t0, "slip_end": t1, "next_start": t2,
                "t_slip": t1 - t0, "t_theta_m": float(t_m - t0), "t_stick": t2 - t1, "t_c": G / M}
    return None
