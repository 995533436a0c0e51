"""Invariants of long shear-cell runs (docs/reliability.md, "Long runs"): for each
run folder of `meltable sweep` (log.cell [+ log.resumeN], params.in, cell.grains)

- every thermo value finite (no NaN, no inf), no "Lost atoms";
- the run reached its final step, or stopped with one of the wall fix's named
  errors (meltable_post.analysis.regime.MELT_THROUGH_ERRORS);
- the gap between the walls' centre planes stayed above one wall-grain diameter
  (the wall fix's own limit) over the run;
- in the last grain dump: melt thickness in [0, max_melt_depth R], temperatures at
  or above theta_0 (the wall sink never cools a grain below it), every value finite;
- the heat content (fix melt/layer outputs latent + sensible) never above what the
  contacts generated (the sinks only remove heat).

    python bench/soak_check.py SWEEP_DIR [SWEEP_DIR ...]     # prints a markdown table
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))

from meltable_post.readers.dump import read_steps  # noqa: E402
from meltable_post.readers.logfile import join_blocks, read_thermo  # noqa: E402
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING  # noqa: E402
from meltable_post.readers.paramfile import read_params  # noqa: E402
from meltable_post.analysis.regime import MELT_THROUGH_ERRORS  # noqa: E402
from meltable_post.drivers.campaign import run_logs  # noqa: E402

HEAT, WALL = MELT_LAYER.of("heat"), WALL_SHEAR_SPRING.of("wall")
WALL_GRAIN_DIAMETER = 1.0        # meltable_post.drivers.packing's wall grains


def check(pdir: Path) -> dict:
    logs = run_logs(pdir)
    text = "\n".join(p.read_text(errors="replace") for p in logs)
    th = join_blocks([b for p in logs for b in read_thermo(str(p))])
    p = read_params(pdir / "params.in")
    values = np.array([np.asarray(v, dtype=float) for v in th.values()])
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    named = bool(errors) and all(any(m in e for m in MELT_THROUGH_ERRORS) for e in errors)
    last = int(th["Step"][-1])
    out = {"point": f"{pdir.parent.name}/{pdir.name}", "steps": last, "complete": last == int(p["nsteps"]) and not errors,
           "named_stop": named, "finite": bool(np.isfinite(values).all()), "lost": "Lost atoms" in text,
           "gap_min": float(np.min(th[WALL("gap")]))}
    stored = np.asarray(th[HEAT("latent")]) + np.asarray(th[HEAT("sensible")])
    out["heat_bounded"] = bool(np.all(stored - stored[0] <= np.asarray(th[HEAT("heat_generated")]) * (1 + 1e-9) + 1e-9))
    steps = read_steps(pdir / "cell.grains")
    step, snap = max(steps.items())
    out["dump_step"] = step
    R, D, T = snap["radius"], snap["f_meltThickness"], snap["f_Temp"]
    out["melt_in_range"] = bool(np.all(D >= 0) and np.all(D <= p["max_melt_depth"] * R * (1 + 1e-12)))
    out["temp_min_minus_theta0"] = float(T.min() - p["theta0"])
    out["dump_finite"] = bool(np.isfinite(snap.data).all())
    return out


def main(argv):
    rows = [check(d) for a in argv for d in sorted(Path(a).glob("G*_r*")) if (d / "log.cell").exists()]
    print("| point | steps | ended | finite | lost atoms | min gap | heat content <= generated | dump step | "
          "melt in [0, f R] | min T - theta_0 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    ok = True
    for r in rows:
        ended = "complete" if r["complete"] else ("wall fix's named error" if r["named_stop"] else "OTHER")
        good = (r["finite"] and not r["lost"] and (r["complete"] or r["named_stop"]) and r["heat_bounded"]
                and r["melt_in_range"] and r["temp_min_minus_theta0"] >= -1e-12 and r["dump_finite"]
                and (r["gap_min"] >= WALL_GRAIN_DIAMETER or r["named_stop"]))
        ok &= good
        print(f"| {r['point']} | {r['steps']} | {ended} | {r['finite']} | {r['lost']} | {r['gap_min']:.2f} | "
              f"{r['heat_bounded']} | {r['dump_step']} | {r['melt_in_range']} | {r['temp_min_minus_theta0']:.3g} |")
    print(f"\n{len(rows)} runs, {'all invariants hold' if ok else 'SOME INVARIANT FAILS'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
