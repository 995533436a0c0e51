"""The tables of a sweep's finished points (`meltable sweep collect`):
points.csv and points.h5, one table per h/Delta, the majority regime of each
point's replicas, and how many points far from the C1-C3 lines came out as
predicted."""
from __future__ import annotations

import json
from pathlib import Path

from ..base import atomic

TABLE_FIELDS = ["point", "G", "M", "h_over_delta", "regime", "predicted_regime", "predicted_regime_measured_v",
                "agrees", "line_distance", "events", "melting_events", "recurrence_t_gamma", "v_star_over_v_D",
                "stress_drop_over_sigma", "max_melt_fraction", "cooling_efold_t_gamma", "t_c_t_gamma",
                "heat_loss_ratio", "slips_starting_welded", "duration_t_gamma", "status", "wall_s", "replica",
                "dt_factor", "packing_seed", "cell", "np", "core_s", "reasons"]
MAJORITY_FIELDS = ["G", "M", "h_over_delta", "replicas", "regimes", "majority", "majority_count", "predicted_regime",
                   "agrees", "line_distance"]


def table(sweep_dir: Path) -> list[dict]:
    rows = []
    for sj in sorted(sweep_dir.glob("*/summary.json")):
        s = json.loads(sj.read_text())
        c = s.get("conditions", {})
        row = {k: s.get(k) for k in TABLE_FIELDS}
        row["point"] = sj.parent.name
        row["reasons"] = "; ".join(s.get("reasons") or [])
        row["line_distance"] = c.get("line_distance")
        row["t_c_t_gamma"] = s["G"] / s["M"] if s.get("G") and s.get("M") else None    # t_c = (G/M) t_gamma
        row["agrees"] = s.get("regime") == s.get("predicted_regime")
        settings = json.loads((sj.parent / "params.json").read_text())["settings"] \
            if (sj.parent / "params.json").exists() else {}
        row["replica"] = settings.get("replica", 0)
        row["dt_factor"] = settings.get("dt_factor", 1.0)
        row["packing_seed"] = settings.get("packing_seed")
        rows.append(row)
    return sorted(rows, key=lambda r: (r["h_over_delta"] or 0, r["G"] or 0, r["M"] or 0, r["replica"], seed_key(r)))


def seed_key(row) -> int:
    """A row's packing seed for sorting (-1: the size's own packing)."""
    return -1 if row.get("packing_seed") is None else row["packing_seed"]


def has_replicas(rows) -> bool:
    """Whether a point (G, M, h/Delta) has more than one run: replicas or other packings."""
    return len({(r["h_over_delta"], r["G"], r["M"]) for r in rows}) < len(rows)


def by_majority(rows) -> list[dict]:
    """One row per point (G, M, h/Delta) over its replicas: their regimes in replica order,
    the majority regime (held by more than half of them; else "split") and its count."""
    groups = {}
    for r in rows:
        groups.setdefault((r["h_over_delta"], r["G"], r["M"]), []).append(r)
    out = []
    for (hd, G, M), reps in sorted(groups.items(), key=lambda kv: tuple(v or 0 for v in kv[0])):
        reps = sorted(reps, key=lambda r: (r["replica"], seed_key(r)))
        regimes = [str(r["regime"]) for r in reps]
        top = max(sorted(set(regimes)), key=regimes.count)
        count = regimes.count(top)
        majority = top if 2 * count > len(regimes) else "split"
        predicted = reps[0]["predicted_regime"]
        out.append({"G": G, "M": M, "h_over_delta": hd, "replicas": len(reps), "regimes": " ".join(regimes),
                    "majority": majority, "majority_count": count if majority != "split" else None,
                    "predicted_regime": predicted, "agrees": majority == predicted,
                    "line_distance": reps[0]["line_distance"]})
    return out


def write_csv(path: Path, fields: list[str], rows):
    """rows (dicts) as a CSV file with the columns `fields`; None as an empty cell."""
    import csv
    with atomic.replacing(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in fields})


def write_majority_table(rows, sweep_dir: Path):
    write_csv(sweep_dir / "points_by_majority.csv", MAJORITY_FIELDS, rows)


FAR = 3.0      # a point farther than this factor from every line is expected to be as predicted (issue 35)


def agreement_lines(rows) -> list[str]:
    """Per h/Delta: how many points lie farther than FAR from every line and how many of
    them came out as predicted; the core-hours of the runs (core_s)."""
    out = []
    for hd in sorted({r["h_over_delta"] for r in rows}):
        pts = [r for r in rows if r["h_over_delta"] == hd]
        far = [r for r in pts if (r["line_distance"] or 0) > FAR]
        ok = sum(1 for r in far if r["agrees"])
        share = f"{100 * ok / len(far):.0f} %" if far else "-"
        core = sum(float(r["core_s"] or 0) for r in pts) / 3600
        out.append(f"h/Delta = {hd:g}: {len(pts)} runs; {len(far)} farther than a factor {FAR:g} from every line, "
                   f"{ok} of them as predicted ({share}); {core:.2f} core-hours")
    return out


def ratio_table_name(h_over_delta: float) -> str:
    return f"phase_diagram_h{h_over_delta:g}.csv"


def write_ratio_tables(rows, folder: Path):
    """One table per h/Delta (ratio_table_name), with the columns of points.csv."""
    folder.mkdir(parents=True, exist_ok=True)
    for hd in sorted({r["h_over_delta"] for r in rows}):
        write_csv(folder / ratio_table_name(hd), TABLE_FIELDS, [r for r in rows if r["h_over_delta"] == hd])


def write_table(rows, sweep_dir: Path):
    import h5py
    import numpy as np
    write_csv(sweep_dir / "points.csv", TABLE_FIELDS, rows)
    with h5py.File(sweep_dir / "points.h5", "w") as h5:
        g = h5.create_group("points")
        for k in TABLE_FIELDS:
            vals = [r[k] for r in rows]
            if all(isinstance(v, (int, float, bool)) or v is None for v in vals) and not all(v is None for v in vals):
                g.create_dataset(k, data=np.array([np.nan if v is None else float(v) for v in vals]))
            else:
                g.create_dataset(k, data=np.array(["" if v is None else str(v) for v in vals], dtype=object),
                                 dtype=h5py.string_dtype())
        g.attrs["description"] = "one row per sweep point (meltable_post.sweep collect)"
